// The frequency loop of ModalResponse over every frequency at once: per input
// kind, the modal coordinates of all frequencies as one matrix product and one
// pass over the modal blocks, then the outputs and the trucks' rows as matrix
// products, into the output PSDs or a recorded sweep. Its construction is
// modal_response_build.cc.
#include <railopt/vehicle/modal_response.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::vehicle {
namespace {
using units::kTwoPi;
using Cx = std::complex<double>;

// sum_j e^{-jw tau_j} row(4 kind + j): a row on the track inputs of one kind.
template <class Row>
Cx TrackFeed(const Row& row, const Cx* phase, int kind) {
  Cx sum = 0.0;
  for (int j = 0; j < 4; ++j) sum += phase[j] * row(4 * kind + j);
  return sum;
}

// The valve commands of the trucks' rows (the valve outputs' sign does not
// matter: they enter the PSDs as |.|^2).
std::array<Cx, 2> CommandsOfRows(const TruckRows& rows) {
  return {rows[0][kCommandRow], rows[1][kCommandRow]};
}
}  // namespace

// Frequency-major work of one sweep. In every matrix, row i holds frequency
// i's real part and row nf + i its imaginary part, so that a step over every
// frequency is one real matrix product (the modal columns and output rows are
// real) or one pass over contiguous columns that the compiler vectorizes.
struct ModalResponse::Batch {
  Eigen::Index nf = 0;
  std::vector<double> w;  // rad/s
  std::vector<std::array<Cx, 4>> phase;
  std::vector<std::array<double, kMaxInputKinds>> psd;
  Eigen::MatrixXd resolvent;    // 2nf x blocks: ModalResponse::Resolvents
  Eigen::MatrixXd coefficient;  // 2nf x input columns: e^{-jw tau} (1, jw, -w^2)
  Eigen::MatrixXd modes;        // 2nf x n: the modal input, then the modal coordinates
  Eigen::MatrixXd outputs, dependent, trucks;
};

// This thread's work matrices, reused by every sweep it runs (their capacity
// is kept); no sweep runs inside another.
ModalResponse::Batch& ModalResponse::ThreadBatch() {
  thread_local Batch batch;
  return batch;
}

void ModalResponse::StartBatch(const track::TrackInput* track, const std::vector<double>& f_hz,
                               double noise_psd, Batch* b) const {
  const size_t nf = f_hz.size();
  b->nf = static_cast<Eigen::Index>(nf);
  b->w.resize(nf);
  b->phase.resize(nf);
  b->psd.resize(nf);
  for (size_t i = 0; i < nf; ++i) {
    const double w = kTwoPi * f_hz[i];
    b->w[i] = w;
    for (int j = 0; j < 4; ++j)
      b->phase[i][static_cast<size_t>(j)] = std::polar(1.0, -w * delay_s_[static_cast<size_t>(j)]);
    b->psd[i] = {0.0, 0.0, noise_psd, noise_psd};
    if (track) track->TemporalPsd(f_hz[i], speed_, &b->psd[i][0], &b->psd[i][1]);
  }
  Resolvents(b);
}

// Per block, the reciprocal that (jw I - D_b)^-1 needs at every frequency:
// 1 / (jw - re) for a real eigenvalue, 1 / det(jw I - D_b) for a pair
// (divisions written out: std::complex division guards inf/nan at a high price).
void ModalResponse::Resolvents(Batch* b) const {
  const Eigen::Index nf = b->nf;
  b->resolvent.resize(2 * nf, static_cast<Eigen::Index>(block_start_.size()));
  for (size_t k = 0; k < block_start_.size(); ++k) {
    const double sr = -block_re_[k], im = block_im_[k];  // jw - re = sr + j w
    double* re = b->resolvent.col(static_cast<Eigen::Index>(k)).data();
    double* ri = re + nf;
    const double* w = b->w.data();
    if (block_size_[k] == 1) {
      for (Eigen::Index i = 0; i < nf; ++i) {
        const double inv = 1.0 / (sr * sr + w[i] * w[i]);
        re[i] = sr * inv;
        ri[i] = -w[i] * inv;
      }
    } else {
      for (Eigen::Index i = 0; i < nf; ++i) {
        const double det_r = sr * sr - w[i] * w[i] + im * im, det_i = 2.0 * sr * w[i];
        const double inv_abs2 = 1.0 / (det_r * det_r + det_i * det_i);
        re[i] = det_r * inv_abs2;
        ri[i] = -det_i * inv_abs2;
      }
    }
  }
}

// Modal coordinates in place: b->modes holds q, becomes (jw I - D)^-1 q, block
// by block at every frequency.
void ModalResponse::ModesInPlace(Batch* b) const {
  const Eigen::Index nf = b->nf;
  const double* w = b->w.data();
  for (size_t k = 0; k < block_start_.size(); ++k) {
    const double* ir = b->resolvent.col(static_cast<Eigen::Index>(k)).data();
    const double* ii = ir + nf;
    double* q0r = b->modes.col(block_start_[k]).data();
    double* q0i = q0r + nf;
    if (block_size_[k] == 1) {
      for (Eigen::Index i = 0; i < nf; ++i) {
        const double qr = q0r[i], qi = q0i[i];
        q0r[i] = qr * ir[i] - qi * ii[i];
        q0i[i] = qr * ii[i] + qi * ir[i];
      }
      continue;
    }
    // (sI - [re im; -im re])^-1 = [sa im; -im sa] / (sa^2 + im^2), sa = sr + j w:
    // n0 = sa q0 + im q1, n1 = sa q1 - im q0.
    const double sr = -block_re_[k], im = block_im_[k];
    double* q1r = b->modes.col(block_start_[k] + 1).data();
    double* q1i = q1r + nf;
    for (Eigen::Index i = 0; i < nf; ++i) {
      const double ar = q0r[i], ai = q0i[i], br = q1r[i], bi = q1i[i];
      const double n0r = sr * ar - w[i] * ai + im * br, n0i = sr * ai + w[i] * ar + im * bi;
      const double n1r = sr * br - w[i] * bi - im * ar, n1i = sr * bi + w[i] * br - im * ai;
      q0r[i] = ir[i] * n0r - ii[i] * n0i;
      q0i[i] = ir[i] * n0i + ii[i] * n0r;
      q1r[i] = ir[i] * n1r - ii[i] * n1i;
      q1i[i] = ir[i] * n1i + ii[i] * n1r;
    }
  }
}

// The modal coordinates of input kind `kind` at every frequency: q = the
// modal input columns times (u, jw u or -w^2 u) with the wheelset's delay
// (one product), then the blocks' resolvents.
void ModalResponse::InputModes(int kind, Batch* b) const {
  const Eigen::Index nf = b->nf;
  if (kind >= kTrackKinds) {  // a command noise: real, no delay
    b->modes.resize(2 * nf, n_);
    b->modes.topRows(nf) = noise_input_.col(kind - kTrackKinds).transpose().replicate(nf, 1);
    b->modes.bottomRows(nf).setZero();
  } else {
    const std::vector<InputColumn>& cols = columns_[kind];
    b->coefficient.resize(2 * nf, static_cast<Eigen::Index>(cols.size()));
    for (size_t c = 0; c < cols.size(); ++c) {
      double* re = b->coefficient.col(static_cast<Eigen::Index>(c)).data();
      for (Eigen::Index i = 0; i < nf; ++i) {
        const double w = b->w[static_cast<size_t>(i)];
        const Cx pj = b->phase[static_cast<size_t>(i)][static_cast<size_t>(cols[c].wheelset)];
        const Cx cf =
            cols[c].order == 0 ? pj : (cols[c].order == 1 ? Cx(0.0, w) * pj : -(w * w) * pj);
        re[i] = cf.real();
        re[nf + i] = cf.imag();
      }
    }
    b->modes.noalias() = b->coefficient * input_[kind].transpose();
  }
  ModesInPlace(b);
}

// The output rows (basis, then dependent) of the modal coordinates at every
// frequency.
void ModalResponse::OutputProducts(Batch* b) const {
  b->outputs.noalias() = b->modes * out_.transpose();
  if (!dependent_rows_.empty())
    b->dependent.noalias() = b->outputs.leftCols(num_basis_) * combine_dependent_.transpose();
}

// The trucks' rows' state and acceleration parts at every frequency.
void ModalResponse::TruckProducts(Batch* b) const {
  b->trucks.noalias() = b->modes * truck_rows_.transpose();
}

TruckRows ModalResponse::TruckRowsAt(const Batch& b, Eigen::Index i, int kind, bool feed) const {
  // State part - w^2 acceleration part; `feed` adds the input kind's direct
  // feed (none for an injection).
  const double w2 = b.w[static_cast<size_t>(i)] * b.w[static_cast<size_t>(i)];
  const Cx* ph = b.phase[static_cast<size_t>(i)].data();
  // A zero part (column -1) reads 0: value - w2 * 0 is the value to the bit.
  const auto part = [&](int p, Eigen::Index r) {
    const int c = truck_column_[static_cast<size_t>(p)];
    return c < 0 ? 0.0 : b.trucks(r, c);
  };
  TruckRows rows;
  for (int t = 0; t < 2; ++t)
    for (int r = 0; r < kNumTruckRows; ++r) {
      const int row = kNumTruckRows * t + r, acc = row + 2 * kNumTruckRows;
      Cx value(part(row, i) - w2 * part(acc, i), part(row, b.nf + i) - w2 * part(acc, b.nf + i));
      if (feed)
        value += kind >= kTrackKinds ? Cx(noise_feed_(row, kind - kTrackKinds))
                                     : TrackFeed(truck_feed_.row(row), ph, kind);
      rows[static_cast<size_t>(t)][static_cast<size_t>(r)] = value;
    }
  return rows;
}

void ModalResponse::AddOutputsAt(const Batch& b, Eigen::Index i, int kind, const Commands& commands,
                                 Workspace* ws, OutputPsds* out) const {
  for (int k = 0; k < num_basis_; ++k) {
    ws->z_re(basis_rows_[static_cast<size_t>(k)]) = b.outputs(i, k);
    ws->z_im(basis_rows_[static_cast<size_t>(k)]) = b.outputs(b.nf + i, k);
  }
  for (size_t j = 0; j < dependent_rows_.size(); ++j) {
    ws->z_re(dependent_rows_[j]) = b.dependent(i, static_cast<Eigen::Index>(j));
    ws->z_im(dependent_rows_[j]) = b.dependent(b.nf + i, static_cast<Eigen::Index>(j));
  }
  const size_t ii = static_cast<size_t>(i);
  OutputRow y;
  Outputs(b.w[ii], b.phase[ii].data(), kind, ws->z_re, ws->z_im, commands, y.data());
  const double s = b.psd[ii][static_cast<size_t>(kind)];
  for (int o = 0; o < kNumOutputs; ++o) out->psd[static_cast<size_t>(o)][ii] += std::norm(y[o]) * s;
  for (int e = 0; coupled_ && e < kNumValveOutputs; ++e)
    out->valve_psd[static_cast<size_t>(e)][ii] += std::norm(y[kNumOutputs + e]) * s;
}
// The outputs (kNumOutputs, then the valve outputs) of the row values z and
// the valve commands at w; `ph` (the wheelset delays' phases) adds the track
// input's direct feed of input kind `kind`.
void ModalResponse::Outputs(double w, const Cx* ph, int kind, const Eigen::VectorXd& z_re,
                            const Eigen::VectorXd& z_im, const Commands& commands, Cx* y) const {
  const Cx jw(0.0, w);
  const double w2 = w * w;
  // A command noise feeds no stroke, only the forces and valve outputs.
  const int noise = kind - kTrackKinds;
  for (int o = 0; o < 5; ++o) y[o] = -w2 * Cx(z_re(o), z_im(o));
  for (int k = 0; k < 2; ++k) {
    Cx feed = 0.0;
    for (int j = 0; noise < 0 && j < 4; ++j)
      feed += ph[j] * stroke_u_[static_cast<size_t>(k)](4 * kind + j);
    const Cx st = Cx(z_re(5 + k), z_im(5 + k)) + feed;
    y[kFrontStroke + k] = st;
    y[kFrontStrokeRate + k] = jw * st;
    y[kFrontForce + k] =
        has_force_ ? Cx(z_re(7 + k), z_im(7 + k)) - w2 * Cx(z_re(9 + k), z_im(9 + k)) : 0.0;
    if (noise >= 0)
      y[kFrontForce + k] += noise_force_(k, noise);
    else if (coupled_)
      y[kFrontForce + k] += TrackFeed(force_u_.row(k), ph, kind);
  }
  for (int e = 0; coupled_ && e < 2; ++e) {
    const size_t ee = static_cast<size_t>(e);
    y[int{kNumOutputs} + int{kFrontValveCommand} + e] = commands[ee];
    Cx& area = y[int{kNumOutputs} + int{kFrontValveArea} + e];
    if (!area_rows_) {
      area = commands[ee];
      continue;
    }
    const int r = kOutRows + e, ra = r + 2;
    area = Cx(z_re(r), z_im(r)) - w2 * Cx(z_re(ra), z_im(ra)) +
           (noise >= 0 ? Cx(noise_valve_(kFrontValveArea + e, noise))
                       : TrackFeed(valve_u_.row(kFrontValveArea + e), ph, kind));
  }
}

ModalResponse::Workspace::Workspace(const ModalResponse& r)
    : z_re(r.num_rows_), z_im(r.num_rows_) {}

void ModalResponse::StartPsds(const std::vector<double>& f_hz, OutputPsds* out) const {
  const size_t nf = f_hz.size();
  out->frequency_hz = f_hz;
  for (auto& v : out->psd) v.assign(nf, 0.0);
  for (auto& v : out->valve_psd) v.assign(coupled_ ? nf : 0, 0.0);
  out->finite = true;
}

namespace {
void CheckFinite(OutputPsds* out) {
  for (size_t i = 0; i < out->frequency_hz.size(); ++i)
    if (!std::isfinite(out->psd[kFrontAccel][i]) || !std::isfinite(out->psd[kFrontStroke][i]))
      out->finite = false;
}
}  // namespace

void ModalResponse::Compute(const track::TrackInput& track, const std::vector<double>& f_hz,
                            OutputPsds* out, double command_noise_psd) const {
  RAILOPT_CHECK(ok_, "modal response used without a valid decomposition");
  StartPsds(f_hz, out);
  Batch& b = ThreadBatch();
  StartBatch(&track, f_hz, command_noise_psd, &b);
  Workspace ws(*this);
  for (int kind = 0; kind < InputKinds(command_noise_psd); ++kind) {
    InputModes(kind, &b);
    OutputProducts(&b);
    if (coupled_) TruckProducts(&b);
    for (Eigen::Index i = 0; i < b.nf; ++i) {
      const Commands c = coupled_ ? CommandsOfRows(TruckRowsAt(b, i, kind, true)) : Commands{};
      AddOutputsAt(b, i, kind, c, &ws, out);
    }
  }
  CheckFinite(out);
}

void ModalResponse::Record(const track::TrackInput& track, const std::vector<double>& f_hz,
                           ResponseSweep* sweep, double command_noise_psd) const {
  RAILOPT_CHECK(ok_, "modal response used without a valid decomposition");
  RAILOPT_CHECK(coupled_, "a response sweep needs a stroke-coupled actuator");
  const int kinds = InputKinds(command_noise_psd);
  Batch& b = ThreadBatch();
  StartBatch(&track, f_hz, command_noise_psd, &b);
  sweep->kinds = kinds;
  sweep->frequency_hz = f_hz;
  sweep->input_psd = b.psd;
  sweep->phase = b.phase;
  sweep->mean_square_weight = LogTrapezoidWeights(f_hz);
  sweep->rows.resize(f_hz.size());
  sweep->transfer.clear();
  sweep->resolvent = b.resolvent;
  for (int kind = 0; kind < kinds; ++kind) {
    InputModes(kind, &b);
    sweep->track_modes[static_cast<size_t>(kind)] = b.modes;
    TruckProducts(&b);
    for (Eigen::Index i = 0; i < b.nf; ++i)
      sweep->rows[static_cast<size_t>(i)][static_cast<size_t>(kind)] =
          TruckRowsAt(b, i, kind, true);
  }
}

void ModalResponse::SweepBatch(const ResponseSweep& sweep, Batch* b) const {
  // The recorded sweep's frequencies, phases, PSDs and resolvents.
  const size_t nf = sweep.frequency_hz.size();
  b->nf = static_cast<Eigen::Index>(nf);
  b->w.resize(nf);
  for (size_t i = 0; i < nf; ++i) b->w[i] = kTwoPi * sweep.frequency_hz[i];
  b->phase = sweep.phase;
  b->psd = sweep.input_psd;
  b->resolvent = sweep.resolvent;
}

void ModalResponse::RecordInjections(ResponseSweep* sweep) const {
  RAILOPT_CHECK(coupled_, "a response sweep needs a stroke-coupled actuator");
  const size_t nf = sweep->frequency_hz.size();
  sweep->transfer.resize(nf);
  Batch& b = ThreadBatch();
  SweepBatch(*sweep, &b);
  for (int k = 0; k < 2; ++k) {
    // A unit injection into truck k's pressure state in the pneumatic
    // convention: the vehicle convention's state is its negative.
    b.modes.resize(2 * b.nf, n_);
    b.modes.topRows(b.nf) = (-injection_.col(k)).transpose().replicate(b.nf, 1);
    b.modes.bottomRows(b.nf).setZero();
    ModesInPlace(&b);
    sweep->injected_modes[static_cast<size_t>(k)] = b.modes;
    TruckProducts(&b);
    for (Eigen::Index i = 0; i < b.nf; ++i)
      sweep->transfer[static_cast<size_t>(i)][static_cast<size_t>(k)] = TruckRowsAt(b, i, 0, false);
  }
}

void ModalResponse::AddInjectedModes(const ResponseSweep& sweep, const InjectedSeries& series,
                                     int kind, Batch* b) const {
  // The loop under the injection is the recorded one with the injections u
  // added through the pressure states: modes += u (injected modes), per
  // frequency.
  const Eigen::Index nf = b->nf;
  for (size_t k = 0; k < 2; ++k) {
    const Eigen::MatrixXd& inj = sweep.injected_modes[k];
    const double* ur = series.u_re[static_cast<size_t>(kind)][k].data();
    const double* ui = series.u_im[static_cast<size_t>(kind)][k].data();
    for (Eigen::Index c = 0; c < n_; ++c) {
      double* er = b->modes.col(c).data();
      double* ei = er + nf;
      const double* ir = inj.col(c).data();
      const double* ii = ir + nf;
      for (Eigen::Index i = 0; i < nf; ++i) {
        er[i] += ur[i] * ir[i] - ui[i] * ii[i];
        ei[i] += ur[i] * ii[i] + ui[i] * ir[i];
      }
    }
  }
}

void ModalResponse::FormPsds(const ResponseSweep& sweep, const Injection& injection,
                             OutputPsds* out) const {
  const size_t nf = sweep.frequency_hz.size();
  const bool injected = !injection.IsZero();
  const int kinds = sweep.kinds;
  RAILOPT_CHECK(coupled_ && sweep.rows.size() == nf && sweep.phase.size() == nf &&
                    sweep.track_modes[0].rows() == static_cast<Eigen::Index>(2 * nf) &&
                    (!injected || sweep.transfer.size() == nf),
                "forming PSDs needs this response's recorded sweep (and injections)");
  StartPsds(sweep.frequency_hz, out);
  Batch& b = ThreadBatch();
  thread_local InjectedSeries series;
  SweepBatch(sweep, &b);
  InjectedSeriesOf(sweep, injection, &series);
  Workspace ws(*this);
  for (int kind = 0; kind < kinds; ++kind) {
    const size_t kk = static_cast<size_t>(kind);
    b.modes = sweep.track_modes[kk];
    if (injected) AddInjectedModes(sweep, series, kind, &b);
    OutputProducts(&b);
    for (Eigen::Index i = 0; i < b.nf; ++i)
      AddOutputsAt(b, i, kind, series.commands[kk][static_cast<size_t>(i)], &ws, out);
  }
  CheckFinite(out);
  out->modal = true;
}

}  // namespace railopt::vehicle
