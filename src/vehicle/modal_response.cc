// The frequency loop of ModalResponse: per frequency, the blocks'
// resolvents, the modal coordinates of each input and the outputs they give,
// into the output PSDs or a recorded sweep. Its construction is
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
}  // namespace

template <int kRows>
void ModalResponse::FixedAxpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im,
                              Eigen::VectorXd* y_re, Eigen::VectorXd* y_im) const {
  // Outputs = rows S P times the modal coordinates: axpy over the modes on
  // fixed-size, vectorized columns.
  Eigen::Matrix<double, kRows, 1> a = Eigen::Matrix<double, kRows, 1>::Zero(), b = a;
  for (int k = 0; k < n_; ++k) {
    const auto col = out_.col(k).template head<kRows>();
    a += eta_re(k) * col;
    b += eta_im(k) * col;
  }
  y_re->head(kRows) = a;
  y_im->head(kRows) = b;
}

void ModalResponse::Axpy(const Eigen::VectorXd& eta_re, const Eigen::VectorXd& eta_im,
                         Eigen::VectorXd* y_re, Eigen::VectorXd* y_im) const {
  switch (out_.rows()) {
    case 2:
      return FixedAxpy<2>(eta_re, eta_im, y_re, y_im);
    case 4:
      return FixedAxpy<4>(eta_re, eta_im, y_re, y_im);
    case 6:
      return FixedAxpy<6>(eta_re, eta_im, y_re, y_im);
    case 8:
      return FixedAxpy<8>(eta_re, eta_im, y_re, y_im);
    case 10:
      return FixedAxpy<10>(eta_re, eta_im, y_re, y_im);
    case 12:
      return FixedAxpy<12>(eta_re, eta_im, y_re, y_im);
    case 14:
      return FixedAxpy<14>(eta_re, eta_im, y_re, y_im);
    case 16:
      return FixedAxpy<16>(eta_re, eta_im, y_re, y_im);
    case 18:
      return FixedAxpy<18>(eta_re, eta_im, y_re, y_im);
    case 20:
      return FixedAxpy<20>(eta_re, eta_im, y_re, y_im);
    default:
      y_re->noalias() = out_ * eta_re;
      y_im->noalias() = out_ * eta_im;
  }
}

// Per block, the reciprocal that (jw I - D_b)^-1 needs: 1 / (jw - re) for a real
// eigenvalue, 1 / det(jw I - D_b) for a pair. The same at w for every input,
// so formed once per frequency (divisions written out: std::complex division
// guards inf/nan at a high price).
void ModalResponse::Resolvents(double w, Workspace* ws) const {
  for (size_t b = 0; b < block_start_.size(); ++b) {
    const double sr = -block_re_[b];  // jw - re = sr + j w
    const auto bi = static_cast<Eigen::Index>(b);
    if (block_size_[b] == 1) {
      const double inv = 1.0 / (sr * sr + w * w);
      ws->res_re(bi) = sr * inv;
      ws->res_im(bi) = -w * inv;
    } else {
      const double im = block_im_[b];
      const double det_r = sr * sr - w * w + im * im, det_i = 2.0 * sr * w;
      const double inv_abs2 = 1.0 / (det_r * det_r + det_i * det_i);
      ws->res_re(bi) = det_r * inv_abs2;
      ws->res_im(bi) = -det_i * inv_abs2;
    }
  }
}

// Modal coordinates: (jw I - D)^-1 q, block by block, with the resolvents of w;
// kRealInput: q_im is zero (an injected command).
template <bool kRealInput>
void ModalResponse::ModesOf(double w, Workspace* ws) const {
  const Eigen::VectorXd &q_re = ws->q_re, &q_im = ws->q_im;
  Eigen::VectorXd &eta_re = ws->eta_re, &eta_im = ws->eta_im;
  for (size_t b = 0; b < block_start_.size(); ++b) {
    const int k = block_start_[b];
    const double ir = ws->res_re(static_cast<Eigen::Index>(b));
    const double ii = ws->res_im(static_cast<Eigen::Index>(b));
    if (block_size_[b] == 1) {
      const double qr = q_re(k), qi = kRealInput ? 0.0 : q_im(k);
      eta_re(k) = qr * ir - qi * ii;
      eta_im(k) = qr * ii + qi * ir;
    } else {
      // (sI - [re im; -im re])^-1 = [sa im; -im sa] / (sa^2 + im^2).
      const double sr = -block_re_[b], im = block_im_[b];
      const double q0r = q_re(k), q1r = q_re(k + 1);
      const double q0i = kRealInput ? 0.0 : q_im(k), q1i = kRealInput ? 0.0 : q_im(k + 1);
      // n0 = sa q0 + im q1, n1 = sa q1 - im q0 (sa = sr + j w)
      const double n0r = sr * q0r - w * q0i + im * q1r, n0i = sr * q0i + w * q0r + im * q1i;
      const double n1r = sr * q1r - w * q1i - im * q0r, n1i = sr * q1i + w * q1r - im * q0i;
      eta_re(k) = ir * n0r - ii * n0i;
      eta_im(k) = ir * n0i + ii * n0r;
      eta_re(k + 1) = ir * n1r - ii * n1i;
      eta_im(k + 1) = ir * n1i + ii * n1r;
    }
  }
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
    : q_re(r.n_),
      q_im(r.n_),
      eta_re(r.n_),
      eta_im(r.n_),
      y_re(r.out_.rows()),
      y_im(r.out_.rows()),
      z_re(r.num_rows_),
      z_im(r.num_rows_),
      dependent_re(r.combine_dependent_.rows()),
      dependent_im(r.combine_dependent_.rows()),
      res_re(static_cast<Eigen::Index>(r.block_start_.size())),
      res_im(static_cast<Eigen::Index>(r.block_start_.size())) {}

template <class Visit>
void ModalResponse::Sweep(const track::TrackInput* track, const std::vector<double>& f_hz,
                          double noise_psd, Visit&& visit) const {
  RAILOPT_CHECK(ok_, "modal response used without a valid decomposition");
  for (size_t i = 0; i < f_hz.size(); ++i) {
    const double w = kTwoPi * f_hz[i];
    Cx ph[4];
    for (int j = 0; j < 4; ++j) ph[j] = std::polar(1.0, -w * delay_s_[static_cast<size_t>(j)]);
    double s[kMaxInputKinds] = {0.0, 0.0, noise_psd, noise_psd};
    if (track) track->TemporalPsd(f_hz[i], speed_, &s[0], &s[1]);
    visit(i, w, ph, s);
  }
}

void ModalResponse::TrackColumn(double w, const Cx* ph, int kind, Workspace* ws) const {
  // q = sum over the modal input columns of (u, jw u or -w^2 u) with the
  // wheelset's delay: axpy on contiguous columns.
  ws->q_im.setZero();
  if (kind >= kTrackKinds) {  // a command noise: real, no delay
    ws->q_re = noise_input_.col(kind - kTrackKinds);
    return;
  }
  const Cx jw(0.0, w);
  const std::vector<InputColumn>& cols = columns_[kind];
  ws->q_re.setZero();
  for (size_t c = 0; c < cols.size(); ++c) {
    const Cx pj = ph[cols[c].wheelset];
    const Cx cf = cols[c].order == 0 ? pj : (cols[c].order == 1 ? jw * pj : -(w * w) * pj);
    const auto col = input_[kind].col(static_cast<Eigen::Index>(c));
    ws->q_re += cf.real() * col;
    ws->q_im += cf.imag() * col;
  }
}

void ModalResponse::AddOutputs(size_t i, double w, const Cx* ph, int kind, double s,
                               const Commands& commands, Workspace* ws, OutputPsds* out) const {
  Axpy(ws->eta_re, ws->eta_im, &ws->y_re, &ws->y_im);
  for (int k = 0; k < num_basis_; ++k) {
    ws->z_re(basis_rows_[static_cast<size_t>(k)]) = ws->y_re(k);
    ws->z_im(basis_rows_[static_cast<size_t>(k)]) = ws->y_im(k);
  }
  if (!dependent_rows_.empty()) {
    ws->dependent_re.noalias() = combine_dependent_ * ws->y_re.head(num_basis_);
    ws->dependent_im.noalias() = combine_dependent_ * ws->y_im.head(num_basis_);
    for (size_t j = 0; j < dependent_rows_.size(); ++j) {
      ws->z_re(dependent_rows_[j]) = ws->dependent_re(static_cast<Eigen::Index>(j));
      ws->z_im(dependent_rows_[j]) = ws->dependent_im(static_cast<Eigen::Index>(j));
    }
  }
  OutputRow y;
  Outputs(w, ph, kind, ws->z_re, ws->z_im, commands, y.data());
  for (int o = 0; o < kNumOutputs; ++o) out->psd[static_cast<size_t>(o)][i] += std::norm(y[o]) * s;
  for (int e = 0; coupled_ && e < kNumValveOutputs; ++e)
    out->valve_psd[static_cast<size_t>(e)][i] += std::norm(y[kNumOutputs + e]) * s;
}

TruckRows ModalResponse::RowsOf(double w, const Cx* ph, int kind, Workspace* ws) const {
  // The trucks' rows alone, state part - w^2 acceleration part formed column
  // by column (what Outputs gives for its rows, without the other rows).
  constexpr int kRows = 2 * kNumTruckRows;
  const double w2 = w * w;
  Eigen::Matrix<double, kRows, 1> re = Eigen::Matrix<double, kRows, 1>::Zero(), im = re;
  for (int k = 0; k < n_; ++k) {
    const auto col = truck_rows_.col(k);
    const Eigen::Matrix<double, kRows, 1> row = col.head<kRows>() - w2 * col.tail<kRows>();
    re += ws->eta_re(k) * row;
    im += ws->eta_im(k) * row;
  }
  TruckRows rows;
  for (int t = 0; t < 2; ++t)
    for (int r = 0; r < kNumTruckRows; ++r) {
      const int row = kNumTruckRows * t + r;
      Cx value(re(row), im(row));
      if (ph)
        value += kind >= kTrackKinds ? Cx(noise_feed_(row, kind - kTrackKinds))
                                     : TrackFeed(truck_feed_.row(row), ph, kind);
      rows[static_cast<size_t>(t)][static_cast<size_t>(r)] = value;
    }
  return rows;
}

namespace {
// The valve commands of the trucks' rows (the valve outputs' sign does not
// matter: they enter the PSDs as |.|^2).
std::array<Cx, 2> CommandsOfRows(const TruckRows& rows) {
  return {rows[0][kCommandRow], rows[1][kCommandRow]};
}
}  // namespace

void ModalResponse::StartPsds(const std::vector<double>& f_hz, OutputPsds* out) const {
  const size_t nf = f_hz.size();
  out->frequency_hz = f_hz;
  for (auto& v : out->psd) v.assign(nf, 0.0);
  for (auto& v : out->valve_psd) v.assign(coupled_ ? nf : 0, 0.0);
  out->finite = true;
}

void ModalResponse::Compute(const track::TrackInput& track, const std::vector<double>& f_hz,
                            OutputPsds* out, double command_noise_psd) const {
  StartPsds(f_hz, out);
  Workspace ws(*this);
  const int kinds = InputKinds(command_noise_psd);
  Sweep(&track, f_hz, command_noise_psd, [&](size_t i, double w, const Cx* ph, const double* s) {
    Resolvents(w, &ws);
    for (int kind = 0; kind < kinds; ++kind) {
      TrackColumn(w, ph, kind, &ws);
      ModesOf<false>(w, &ws);
      const Commands c = coupled_ ? CommandsOfRows(RowsOf(w, ph, kind, &ws)) : Commands{};
      AddOutputs(i, w, ph, kind, s[kind], c, &ws, out);
    }
    if (!std::isfinite(out->psd[kFrontAccel][i]) || !std::isfinite(out->psd[kFrontStroke][i]))
      out->finite = false;
  });
}

void ModalResponse::Record(const track::TrackInput& track, const std::vector<double>& f_hz,
                           ResponseSweep* sweep, double command_noise_psd) const {
  RAILOPT_CHECK(coupled_, "a response sweep needs a stroke-coupled actuator");
  const int kinds = InputKinds(command_noise_psd);
  sweep->kinds = kinds;
  sweep->frequency_hz = f_hz;
  sweep->input_psd.resize(f_hz.size());
  sweep->mean_square_weight = LogTrapezoidWeights(f_hz);
  sweep->rows.resize(f_hz.size());
  sweep->phase.resize(f_hz.size());
  sweep->transfer.clear();
  const auto columns = static_cast<Eigen::Index>(kinds * f_hz.size());
  sweep->track_modes[0].resize(n_, columns);
  sweep->track_modes[1].resize(n_, columns);
  const auto nblocks = static_cast<Eigen::Index>(block_start_.size());
  sweep->resolvents[0].resize(nblocks, static_cast<Eigen::Index>(f_hz.size()));
  sweep->resolvents[1].resize(nblocks, static_cast<Eigen::Index>(f_hz.size()));
  Workspace ws(*this);
  Sweep(&track, f_hz, command_noise_psd, [&](size_t i, double w, const Cx* ph, const double* s) {
    std::copy(s, s + kMaxInputKinds, sweep->input_psd[i].begin());
    std::copy(ph, ph + 4, sweep->phase[i].begin());
    Resolvents(w, &ws);
    sweep->resolvents[0].col(static_cast<Eigen::Index>(i)) = ws.res_re;
    sweep->resolvents[1].col(static_cast<Eigen::Index>(i)) = ws.res_im;
    for (int kind = 0; kind < kinds; ++kind) {
      TrackColumn(w, ph, kind, &ws);
      ModesOf<false>(w, &ws);
      const auto column = static_cast<Eigen::Index>(kinds * i) + kind;
      sweep->track_modes[0].col(column) = ws.eta_re;
      sweep->track_modes[1].col(column) = ws.eta_im;
      sweep->rows[i][static_cast<size_t>(kind)] = RowsOf(w, ph, kind, &ws);
    }
  });
}

void ModalResponse::RecordInjections(ResponseSweep* sweep) const {
  RAILOPT_CHECK(coupled_, "a response sweep needs a stroke-coupled actuator");
  const size_t nf = sweep->frequency_hz.size();
  sweep->transfer.resize(nf);
  sweep->injected_modes[0].resize(n_, static_cast<Eigen::Index>(2 * nf));
  sweep->injected_modes[1].resize(n_, static_cast<Eigen::Index>(2 * nf));
  Workspace ws(*this);
  for (size_t i = 0; i < nf; ++i) {
    const double w = kTwoPi * sweep->frequency_hz[i];
    ws.res_re = sweep->resolvents[0].col(static_cast<Eigen::Index>(i));
    ws.res_im = sweep->resolvents[1].col(static_cast<Eigen::Index>(i));
    for (int k = 0; k < 2; ++k) {
      // A unit injection into truck k's pressure state in the pneumatic
      // convention: the vehicle convention's state is its negative.
      ws.q_re = -injection_.col(k);
      ModesOf<true>(w, &ws);
      const auto column = static_cast<Eigen::Index>(2 * i) + k;
      sweep->injected_modes[0].col(column) = ws.eta_re;
      sweep->injected_modes[1].col(column) = ws.eta_im;
      sweep->transfer[i][static_cast<size_t>(k)] = RowsOf(w, nullptr, 0, &ws);
    }
  }
}

void ModalResponse::FormPsds(const ResponseSweep& sweep, const Injection& injection,
                             OutputPsds* out) const {
  const size_t nf = sweep.frequency_hz.size();
  const bool injected = !injection.IsZero();
  const int kinds = sweep.kinds;
  RAILOPT_CHECK(coupled_ && sweep.rows.size() == nf && sweep.phase.size() == nf &&
                    sweep.track_modes[0].cols() == static_cast<Eigen::Index>(kinds * nf) &&
                    (!injected || sweep.transfer.size() == nf),
                "forming PSDs needs this response's recorded sweep (and injections)");
  StartPsds(sweep.frequency_hz, out);
  Workspace ws(*this);
  for (size_t i = 0; i < nf; ++i) {
    const double w = kTwoPi * sweep.frequency_hz[i];
    const Cx* ph = sweep.phase[i].data();
    const InjectedResponse response = InjectedAt(sweep, i, injection);
    for (int kind = 0; kind < kinds; ++kind) {
      const auto column = static_cast<Eigen::Index>(kinds * i) + kind;
      const size_t kk = static_cast<size_t>(kind);
      ws.eta_re = sweep.track_modes[0].col(column);
      ws.eta_im = sweep.track_modes[1].col(column);
      // The loop under the injection is the recorded one with the injections
      // u added through the pressure states.
      for (int k = 0; injected && k < 2; ++k) {
        const Cx u = response.injected[kk][static_cast<size_t>(k)];
        const auto inj_re = sweep.injected_modes[0].col(static_cast<Eigen::Index>(2 * i) + k);
        const auto inj_im = sweep.injected_modes[1].col(static_cast<Eigen::Index>(2 * i) + k);
        ws.eta_re += u.real() * inj_re - u.imag() * inj_im;
        ws.eta_im += u.real() * inj_im + u.imag() * inj_re;
      }
      AddOutputs(i, w, ph, kind, sweep.input_psd[i][kk], CommandsOfRows(response.rows[kk]), &ws,
                 out);
    }
    if (!std::isfinite(out->psd[kFrontAccel][i]) || !std::isfinite(out->psd[kFrontStroke][i]))
      out->finite = false;
  }
  out->modal = true;
}

}  // namespace railopt::vehicle
