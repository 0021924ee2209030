#include <railopt/vehicle/frequency_response.h>

#include <cmath>
#include <complex>
#include <vector>

#include <railopt/core/deadline.h>
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/modal_response.h>

namespace railopt::vehicle {
namespace {
using units::kTwoPi;
using Cx = std::complex<double>;
using CMat15 = Eigen::Matrix<Cx, kDof, kDof>;
using CVec15 = Eigen::Matrix<Cx, kDof, 1>;
}  // namespace

const char* OutputName(Output o) {
  static const char* kNames[kNumOutputs] = {"front_accel", "rear_accel",        "cg_accel",
                                            "yaw_accel",   "roll_accel",        "front_stroke",
                                            "rear_stroke", "front_stroke_rate", "rear_stroke_rate",
                                            "front_force", "rear_force"};
  return kNames[o];
}

bool FrequencyGrid::IsValid(std::string* error) const {
  if (!(f_min_hz > 0.0 && f_max_hz > f_min_hz && points_per_decade >= 2.0 &&
        std::isfinite(f_max_hz) && points_per_decade <= 10000.0 && split_hz >= 0.0 &&
        low_points_per_decade >= 2.0 && low_points_per_decade <= 10000.0)) {
    if (error) *error = "frequency grid needs 0 < f_min < f_max and 2 <= points_per_decade <= 1e4";
    return false;
  }
  return true;
}

std::vector<double> FrequencyGrid::Build() const {
  auto segment = [](double lo, double hi, double ppd, std::vector<double>* f) {
    const double decades = std::log10(hi / lo);
    const int n = std::max(1, static_cast<int>(std::ceil(decades * ppd)));
    f->reserve(f->size() + static_cast<size_t>(n) + 1);  // one block per segment, not ~9
    for (int i = f->empty() ? 0 : 1; i <= n; ++i)
      f->push_back(lo * std::pow(10.0, decades * i / n));
  };
  std::vector<double> f;
  if (split_hz > f_min_hz && split_hz < f_max_hz) {
    segment(f_min_hz, split_hz, low_points_per_decade, &f);
    segment(split_hz, f_max_hz, points_per_decade, &f);
  } else {
    segment(f_min_hz, f_max_hz, points_per_decade, &f);
  }
  return f;
}

namespace {

using CGain = Eigen::Matrix<Cx, kChannels, kDof>;
using CInputs = Eigen::Matrix<Cx, kDof, 2>;  // one column per track input kind

// The frequency-independent parts of eq 3.4.5's direct solve, formed once
// outside the frequency loop.
struct DirectSolveParts {
  DirectSolveParts(const LateralMatrices& m, const ControlGains& g,
                   const std::vector<ControlGains>* dgains) {
    const Mat15 dkm = m.D * g.km, dkc = m.D * g.kc, dkk = m.D * g.kk;
    const size_t np = dgains ? dgains->size() : 0;
    // With derivatives asked the actuator response is needed even at zero
    // gains (Z is unchanged: TF times a zero matrix).
    active = !g.IsZero() || np > 0;
    dx_d = m.D.cast<Cx>();
    dkm_x.resize(np);
    dkc_x.resize(np);
    dkk_x.resize(np);
    for (size_t j = 0; j < np; ++j) {
      dkm_x[j] = (*dgains)[j].km.cast<Cx>();
      dkc_x[j] = (*dgains)[j].kc.cast<Cx>();
      dkk_x[j] = (*dgains)[j].kk.cast<Cx>();
    }
    row_accel[kFrontAccel] = m.passenger[0];
    row_accel[kRearAccel] = m.passenger[1];
    row_accel[kCgAccel] = Vec15::Unit(kYc);
    row_accel[kYawAccel] = Vec15::Unit(kPsiC);
    row_accel[kRollAccel] = Vec15::Unit(kPhiC);
    kx = m.K.cast<Cx>();
    cx = m.C.cast<Cx>();
    mx = m.M.cast<Cx>();
    dkmx = dkm.cast<Cx>();
    dkcx = dkc.cast<Cx>();
    dkkx = dkk.cast<Cx>();
  }

  // Z(jw) of eq 3.4.5, with TF on the acceleration feedback too when causal.
  void DynamicStiffness(double w, Cx tf, Cx tfm, CMat15* z) const {
    const Cx jw(0.0, w);
    if (active) {
      *z = (kx - tf * dkkx) + jw * (cx - tf * dkcx) - (w * w) * (mx - tfm * dkmx);
    } else {
      *z = kx + jw * cx - (w * w) * mx;
    }
  }

  bool active = false;
  CMat15 kx, cx, mx;        // K, C, M
  CMat15 dkmx, dkcx, dkkx;  // D Km, D Kc, D Kk
  // Output rows acting on x (x'' = -w^2 x, x' = jw x).
  Vec15 row_accel[5];
  // dZ/dp_j = D (dG_j terms) has rank <= kChannels: dZ x is formed as D (dG x).
  Eigen::Matrix<Cx, kDof, kChannels> dx_d;
  std::vector<CGain> dkm_x, dkc_x, dkk_x;
};

// The track inputs' right-hand sides of eq 3.4.5 (one column per input kind)
// and their direct feed into the strokes (stroke_u[kind][truck]), the
// wheelset delays as phase factors.
void TrackRightHandSides(const LateralMatrices& m, double w, CInputs* rhs, Cx stroke_u[2][2]) {
  const Cx jw(0.0, w);
  Cx ph[4];
  for (int j = 0; j < 4; ++j) ph[j] = std::polar(1.0, -w * m.delay_s[static_cast<size_t>(j)]);
  rhs->setZero();
  for (int kind = 0; kind < 2; ++kind) stroke_u[kind][0] = stroke_u[kind][1] = 0.0;
  for (int j = 0; j < 4; ++j) {
    for (int kind = 0; kind < 2; ++kind) {
      const int col = 4 * kind + j;
      rhs->col(kind) += ph[j] * (m.BK.col(col).cast<Cx>() + jw * m.BC.col(col).cast<Cx>() -
                                 (w * w) * m.BM.col(col).cast<Cx>());
      for (int k = 0; k < 2; ++k)
        stroke_u[kind][k] += ph[j] * m.stroke_u[static_cast<size_t>(k)](col);
    }
  }
}

// The outputs y (kNumOutputs) of one input's response xc: accelerations,
// strokes and their rates, actuator forces. `stroke_feed`: the input's direct
// feed into the two strokes; `noise`: the channel a command noise enters on
// (through `noise_gain`), -1 for a track input.
template <class Column>
void DirectOutputs(const DirectSolveParts& p, const LateralMatrices& m, const ControlGains& g,
                   double w, Cx tf, Cx tfm, const Column& xc, const Cx* stroke_feed, int noise,
                   const Eigen::Matrix<Cx, 2, 2>& noise_gain, Cx* y) {
  const Cx jw(0.0, w);
  for (int o = 0; o < 5; ++o) y[o] = -(w * w) * p.row_accel[o].cast<Cx>().dot(xc);
  for (int k = 0; k < 2; ++k) {
    const Cx st = m.stroke_x[static_cast<size_t>(k)].cast<Cx>().dot(xc) + stroke_feed[k];
    y[kFrontStroke + k] = st;
    y[kFrontStrokeRate + k] = jw * st;
    if (p.active) {
      // .dot conjugates its (real) first argument: a plain sum.
      const Cx cmd_lag = g.kk.row(k).transpose().cast<Cx>().dot(xc) +
                         jw * g.kc.row(k).transpose().cast<Cx>().dot(xc);
      const Cx cmd_acc = -(w * w) * g.km.row(k).transpose().cast<Cx>().dot(xc);
      y[kFrontForce + k] = tf * cmd_lag + tfm * cmd_acc;
      if (noise == k) y[kFrontForce + k] += noise_gain(k, k);
    } else {
      y[kFrontForce + k] = 0.0;
    }
  }
}

// d PSD / d p_j at frequency index i of each gain derivative dgains[j]:
// Z is affine in the gains (eq 3.4.5), so dZ/dp = D (-TF dKk - jw TF dKc +
// w^2 TFm dKm) and dx = -Z^-1 dZ x; y_all: the track inputs' outputs at x.
void AddGainDerivativePsds(const DirectSolveParts& p, const LateralMatrices& m,
                           const ControlGains& g, const std::vector<ControlGains>& dgains, double w,
                           Cx tf, Cx tfm, const Eigen::PartialPivLU<CMat15>& lu, const CInputs& x,
                           const Cx y_all[2][kNumOutputs], const double* s, size_t i,
                           std::vector<OutputPsdArray>* dpsd) {
  const Cx jw(0.0, w);
  Eigen::Matrix<Cx, kChannels, 2> dgx;
  CInputs dx;
  for (size_t j = 0; j < dgains.size(); ++j) {
    const ControlGains& dg = dgains[j];
    dgx.noalias() = (-tf) * (p.dkk_x[j] * x) + (-jw * tf) * (p.dkc_x[j] * x) +
                    ((w * w) * tfm) * (p.dkm_x[j] * x);
    dx.noalias() = -lu.solve(p.dx_d * dgx);
    for (int kind = 0; kind < 2; ++kind) {
      const auto xc = x.col(kind);
      const auto dxc = dx.col(kind);
      const Cx* y = y_all[kind];
      Cx dy[kNumOutputs];
      for (int o = 0; o < 5; ++o) dy[o] = -(w * w) * p.row_accel[o].cast<Cx>().dot(dxc);
      for (int k = 0; k < 2; ++k) {
        // stroke_u does not depend on the gains.
        const Cx dst = m.stroke_x[static_cast<size_t>(k)].cast<Cx>().dot(dxc);
        dy[kFrontStroke + k] = dst;
        dy[kFrontStrokeRate + k] = jw * dst;
        // f = TF (Kk + jw Kc) x + TFm (-w^2 Km) x: product rule in (G, x).
        const Cx dcmd_lag = g.kk.row(k).transpose().cast<Cx>().dot(dxc) +
                            jw * g.kc.row(k).transpose().cast<Cx>().dot(dxc) +
                            dg.kk.row(k).transpose().cast<Cx>().dot(xc) +
                            jw * dg.kc.row(k).transpose().cast<Cx>().dot(xc);
        const Cx dcmd_acc = -(w * w) * (g.km.row(k).transpose().cast<Cx>().dot(dxc) +
                                        dg.km.row(k).transpose().cast<Cx>().dot(xc));
        dy[kFrontForce + k] = tf * dcmd_lag + tfm * dcmd_acc;
      }
      for (int o = 0; o < kNumOutputs; ++o) {
        const double dh2 = 2.0 * (std::conj(y[o]) * dy[o]).real();
        (*dpsd)[j][static_cast<size_t>(o)][i] += dh2 * s[kind];
      }
    }
  }
}

// The reference: eq 3.4.5 solved by a complex LU at every frequency.
void ComputeOutputPsdsDirect(const LateralMatrices& m, const ControlGains& g, const Actuator& act,
                             const track::TrackInput& track, const std::vector<double>& f_hz,
                             OutputPsds* out, const std::vector<ControlGains>* dgains = nullptr,
                             std::vector<OutputPsdArray>* dpsd = nullptr, double noise_psd = 0.0) {
  out->modal = false;
  const size_t nf = f_hz.size();
  out->frequency_hz = f_hz;
  for (auto& v : out->psd) v.assign(nf, 0.0);
  out->finite = true;
  const DirectSolveParts p(m, g, dgains);
  if (dpsd) {
    dpsd->assign(dgains ? dgains->size() : 0, OutputPsdArray{});
    for (auto& a : *dpsd)
      for (auto& v : a) v.assign(nf, 0.0);
  }
  const bool lag_acc = act.lag_acceleration_feedback;
  const Cx no_feed[2] = {0.0, 0.0};  // a command noise has no direct stroke feed
  CMat15 z;
  CInputs rhs, x, x_noise;
  Eigen::PartialPivLU<CMat15> lu;
  for (size_t i = 0; i < nf; ++i) {
    core::CheckDeadline();
    const double w = kTwoPi * f_hz[i];
    Cx tf(1.0, 0.0), tfm(1.0, 0.0);
    if (p.active) {
      tf = act.Response(w);
      tfm = lag_acc ? tf : Cx(1.0, 0.0);
    }
    p.DynamicStiffness(w, tf, tfm, &z);
    Cx stroke_u[2][2];  // [input kind][truck]
    TrackRightHandSides(m, w, &rhs, stroke_u);
    lu.compute(z);
    x.noalias() = lu.solve(rhs);
    // A command noise on channel k enters as Km x'' does: the force D_k TFm nu.
    // (On a channel the controller uses, as in BuildClosedLoop.)
    const bool noisy = p.active && noise_psd > 0.0;
    Eigen::Matrix<Cx, 2, 2> noise_gain = Eigen::Matrix<Cx, 2, 2>::Zero();
    for (int k = 0; k < 2; ++k) noise_gain(k, k) = g.ChannelUsed(k) ? tfm : Cx(0.0);
    if (noisy) x_noise.noalias() = lu.solve(m.D.leftCols(2).cast<Cx>() * noise_gain);

    double s[kMaxInputKinds] = {0.0, 0.0, noise_psd, noise_psd};
    track.TemporalPsd(f_hz[i], m.speed, &s[0], &s[1]);
    Cx y_all[2][kNumOutputs];
    for (int kind = 0; kind < (noisy ? int{kMaxInputKinds} : kTrackKinds); ++kind) {
      const int noise = kind - kTrackKinds;
      const auto xc = noise < 0 ? x.col(kind) : x_noise.col(noise);
      Cx y_noise[kNumOutputs];
      Cx* y = noise < 0 ? y_all[kind] : y_noise;
      DirectOutputs(p, m, g, w, tf, tfm, xc, noise < 0 ? stroke_u[kind] : no_feed, noise,
                    noise_gain, y);
      for (int o = 0; o < kNumOutputs; ++o) {
        const double h2 = std::norm(y[o]);
        out->psd[static_cast<size_t>(o)][i] += h2 * s[kind];
      }
    }
    if (!std::isfinite(out->psd[kFrontAccel][i]) || !std::isfinite(out->psd[kFrontStroke][i]))
      out->finite = false;
    if (dgains) AddGainDerivativePsds(p, m, g, *dgains, w, tf, tfm, lu, x, y_all, s, i, dpsd);
  }
}

}  // namespace

void ComputeOutputPsdsOfClosedLoop(const LateralMatrices& m, const ClosedLoop& cl,
                                   const track::TrackInput& track, const std::vector<double>& f_hz,
                                   OutputPsds* out, double command_noise_psd) {
  out->modal = false;
  const size_t nf = f_hz.size();
  const Eigen::Index n = cl.a.rows();
  out->frequency_hz = f_hz;
  for (auto& v : out->psd) v.assign(nf, 0.0);
  for (auto& v : out->valve_psd) v.assign(cl.stroke_coupled ? nf : 0, 0.0);
  out->finite = true;
  Vec15 row_accel[5] = {m.passenger[0], m.passenger[1], Vec15::Unit(kYc), Vec15::Unit(kPsiC),
                        Vec15::Unit(kPhiC)};
  const Eigen::MatrixXcd a = cl.a.cast<Cx>(), b = cl.b.cast<Cx>();
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu;
  for (size_t i = 0; i < nf; ++i) {
    core::CheckDeadline();
    const double w = kTwoPi * f_hz[i], w2 = w * w;
    const Cx jw(0.0, w);
    lu.compute(jw * Eigen::MatrixXcd::Identity(n, n) - a);
    double s[kMaxInputKinds] = {0.0, 0.0, command_noise_psd, command_noise_psd};
    track.TemporalPsd(f_hz[i], m.speed, &s[0], &s[1]);
    for (int kind = 0; kind < InputKinds(command_noise_psd); ++kind) {
      // u: the delayed inputs of this kind; q = (BK + jw BC - w^2 BM) u. A
      // command noise: its column and direct feeds (ClosedLoop::noise_b).
      const int noise = kind - kTrackKinds;
      Eigen::Matrix<Cx, kTrackInputs, 1> u = Eigen::Matrix<Cx, kTrackInputs, 1>::Zero();
      for (int j = 0; noise < 0 && j < 4; ++j) u(4 * kind + j) = std::polar(1.0, -w * m.delay_s[j]);
      const Eigen::Matrix<Cx, kDof, 1> q =
          (m.BK.cast<Cx>() + jw * m.BC.cast<Cx>() - w2 * m.BM.cast<Cx>()) * u;
      Eigen::VectorXcd rhs = b * q;
      if (cl.stroke_coupled)
        rhs += cl.input_u[0].cast<Cx>() * u + jw * (cl.input_u[1].cast<Cx>() * u);
      if (noise >= 0) rhs = cl.noise_b.col(noise).cast<Cx>();
      const Eigen::VectorXcd z = lu.solve(rhs);
      const Eigen::Matrix<Cx, kDof, 1> x = z.head(kDof);
      Cx y[kNumOutputs];
      for (int o = 0; o < 5; ++o) y[o] = -w2 * (row_accel[o].transpose().cast<Cx>() * x)(0);
      for (int k = 0; k < 2; ++k) {
        const Cx st = (m.stroke_x[k].transpose().cast<Cx>() * x)(0) +
                      (m.stroke_u[k].transpose().cast<Cx>() * u)(0);
        y[kFrontStroke + k] = st;
        y[kFrontStrokeRate + k] = jw * st;
        y[kFrontForce + k] =
            (cl.force.row(k).cast<Cx>() * z)(0) - w2 * (cl.force_acc.row(k).cast<Cx>() * x)(0);
        if (cl.stroke_coupled) y[kFrontForce + k] += (cl.force_u.row(k).cast<Cx>() * u)(0);
        if (noise >= 0) y[kFrontForce + k] += cl.noise_force(k, noise);
      }
      for (int o = 0; o < kNumOutputs; ++o)
        out->psd[static_cast<size_t>(o)][i] += std::norm(y[o]) * s[kind];
      for (int e = 0; cl.stroke_coupled && e < kNumValveOutputs; ++e) {
        const Cx v =
            (cl.extra.row(e).cast<Cx>() * z)(0) - w2 * (cl.extra_acc.row(e).cast<Cx>() * x)(0) +
            (cl.extra_u.row(e).cast<Cx>() * u)(0) + (noise >= 0 ? cl.noise_extra(e, noise) : 0.0);
        out->valve_psd[static_cast<size_t>(e)][i] += std::norm(v) * s[kind];
      }
    }
    if (!std::isfinite(out->psd[kFrontAccel][i]) || !std::isfinite(out->psd[kFrontStroke][i]))
      out->finite = false;
  }
}

void ComputeOutputPsds(const LateralMatrices& m, const ControlGains& g, const Actuator& act,
                       const track::TrackInput& track, const std::vector<double>& f_hz,
                       OutputPsds* out, ResponseMethod method, double command_noise_psd) {
  const bool passive = g.IsZero() && !act.stroke_coupled();
  if (method == ResponseMethod::kAuto && (act.rational() || passive)) {
    const ModalResponse modal(m, BuildClosedLoop(m, g, passive ? Actuator{} : act));
    if (modal.ok()) {
      modal.Compute(track, f_hz, out, command_noise_psd);
      out->modal = true;
      return;
    }
  }
  // eq 3.4.5's direct form has no stroke input: the state-space solve instead.
  if (act.stroke_coupled())
    return ComputeOutputPsdsOfClosedLoop(m, BuildClosedLoop(m, g, act), track, f_hz, out,
                                         command_noise_psd);
  ComputeOutputPsdsDirect(m, g, act, track, f_hz, out, nullptr, nullptr, command_noise_psd);
}

void ComputeOutputPsdsWithGainDerivatives(const LateralMatrices& m, const ControlGains& g,
                                          const Actuator& act, const track::TrackInput& track,
                                          const std::vector<double>& f_hz,
                                          const std::vector<ControlGains>& dgains, OutputPsds* out,
                                          std::vector<OutputPsdArray>* dpsd) {
  RAILOPT_CHECK(dpsd != nullptr, "dpsd is required");
  ComputeOutputPsdsDirect(m, g, act, track, f_hz, out, &dgains, dpsd);
}

namespace {
// The log steps ln(f_i / f_(i-1)) of the last grid this thread integrated on:
// an evaluation integrates a dozen PSDs on one grid, and the logarithms were
// most of the integral's cost. The same values as computed in place.
const std::vector<double>& LogSteps(const std::vector<double>& f) {
  thread_local std::vector<double> grid, steps;
  if (grid != f) {
    grid = f;
    steps.assign(f.size(), 0.0);
    for (size_t i = 1; i < f.size(); ++i) steps[i] = std::log(f[i] / f[i - 1]);
  }
  return steps;
}
}  // namespace

double MeanSquareLogTrapezoid(const std::vector<double>& f, const std::vector<double>& psd) {
  RAILOPT_CHECK(f.size() == psd.size(), "grid and psd sizes differ");
  const std::vector<double>& dl = LogSteps(f);
  double sum = 0.0;
  for (size_t i = 1; i < f.size(); ++i)
    sum += 0.5 * dl[i] * (f[i] * psd[i] + f[i - 1] * psd[i - 1]);
  return sum;
}

std::vector<double> LogTrapezoidWeights(const std::vector<double>& f) {
  const std::vector<double>& dl = LogSteps(f);
  std::vector<double> weight(f.size(), 0.0);
  for (size_t i = 1; i < f.size(); ++i) {
    const double half = 0.5 * dl[i];
    weight[i] += half * f[i];
    weight[i - 1] += half * f[i - 1];
  }
  return weight;
}

}  // namespace railopt::vehicle
