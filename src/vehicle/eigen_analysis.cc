#include <railopt/vehicle/eigen_analysis.h>

#include <algorithm>
#include <cmath>

#include <railopt/core/deadline.h>
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/vehicle/critical_speed_continuation.h>
#include <railopt/vehicle/real_eigenvalues.h>

namespace railopt::vehicle {
namespace {
using units::kTwoPi;
}

namespace {

// The feedback restricted to the used channels, and the actuator realization.
struct Loop {
  std::vector<int> used;
  Eigen::MatrixXd ds, km, kc, kk;  // D columns (kDof x nu) and gain rows (nu x kDof)
  Eigen::MatrixXd aa, cxi;         // actuator: per channel xi' = aa xi + bb fi; f0 = cxi xi + ..
  Eigen::VectorXd bb;
  Eigen::RowVectorXd cc;
  double d = 0.0;                                // direct share of the lagged command
  double dm = 0.0;                               // direct share of the acceleration command
  double bm = 0.0;                               // lagged share of the acceleration command
  int ns = 0;                                    // actuator states per channel
  int nxi = 0;                                   // all actuator states
  Eigen::PartialPivLU<Eigen::MatrixXd> meff_lu;  // of M - dm Ds Km
  // Stroke-coupled actuator: xi' += by y + bv y', f0 += dy y, with the stroke
  // y = sx x + su u of each used channel's truck (zero otherwise).
  bool coupled = false;
  Eigen::VectorXd by, bv;
  double dy = 0.0;
  Eigen::MatrixXd sx, su;  // nu x kDof, nu x kTrackInputs
};

Loop MakeLoop(const LateralMatrices& m, const ControlGains& g, const Actuator& act) {
  RAILOPT_CHECK(act.rational(), "state matrix needs a rational actuator");
  Loop l;
  l.coupled = act.stroke_coupled();
  for (int c = 0; c < kChannels; ++c) {
    // A stroke-coupled actuator sits on each truck's lateral channel, gains or not.
    RAILOPT_CHECK(!l.coupled || c < 2 || !g.ChannelUsed(c),
                  "a stroke-coupled actuator acts on the lateral channels only");
    if (g.ChannelUsed(c) || (l.coupled && c < 2)) l.used.push_back(c);
  }
  const int nu = static_cast<int>(l.used.size());
  act.StateSpace(&l.aa, &l.bb, &l.cc, &l.d);
  l.ns = act.num_states();
  const bool causal = act.lag_acceleration_feedback;
  l.dm = causal ? l.d : 1.0;
  l.bm = causal ? 1.0 : 0.0;
  l.ds.resize(kDof, nu);
  l.km.resize(nu, kDof);
  l.kc.resize(nu, kDof);
  l.kk.resize(nu, kDof);
  l.sx = Eigen::MatrixXd::Zero(nu, kDof);
  l.su = Eigen::MatrixXd::Zero(nu, kTrackInputs);
  for (int i = 0; i < nu; ++i) {
    const int c = l.used[static_cast<size_t>(i)];
    l.ds.col(i) = m.D.col(c);
    l.km.row(i) = g.km.row(c);
    l.kc.row(i) = g.kc.row(c);
    l.kk.row(i) = g.kk.row(c);
    if (l.coupled) {
      l.sx.row(i) = m.stroke_x[static_cast<size_t>(c)].transpose();
      l.su.row(i) = m.stroke_u[static_cast<size_t>(c)].transpose();
    }
  }
  l.by = l.coupled ? act.pneumatic.b_y : Eigen::VectorXd::Zero(l.ns);
  l.bv = l.coupled ? act.pneumatic.b_v : Eigen::VectorXd::Zero(l.ns);
  l.dy = l.coupled ? act.pneumatic.d_y : 0.0;
  l.nxi = nu * l.ns;
  l.cxi = Eigen::MatrixXd::Zero(nu, l.nxi);
  // An actuator without states (ideal) has an empty cxi: a block of it would offset a null
  // data pointer.
  if (l.ns > 0) {
    for (int i = 0; i < nu; ++i) l.cxi.block(i, i * l.ns, 1, l.ns) = l.cc;
  }
  l.meff_lu.compute(m.M - l.dm * l.ds * l.km);
  return l;
}

// State matrix for damping `c` and stiffness `k`. With `homogeneous` the parts
// that do not scale with (c, k) -- identity block, actuator dynamics, the
// Kc and Kk feedback, the stroke coupling and the actuator output into x''
// -- are left out, so that the result is linear in (c, k) (used for the speed
// split of C).
Eigen::MatrixXd AssembleA(const Loop& l, const Mat15& c, const Mat15& k, bool homogeneous) {
  const double one = homogeneous ? 0.0 : 1.0;
  // x'' = ax x + av x' + axi xi (+ Meff^-1 q); f0 carries d_y y = d_y sx x.
  const Eigen::MatrixXd ax = l.meff_lu.solve(-(k - one * l.ds * (l.d * l.kk + l.dy * l.sx)));
  const Eigen::MatrixXd av = l.meff_lu.solve(-(c - one * l.d * l.ds * l.kc));
  const int n = 2 * kDof + l.nxi;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  if (!homogeneous) a.block(0, kDof, kDof, kDof).setIdentity();
  a.block(kDof, 0, kDof, kDof) = ax;
  a.block(kDof, kDof, kDof, kDof) = av;
  if (l.nxi > 0) {
    const Eigen::MatrixXd axi = one * l.meff_lu.solve(l.ds * l.cxi);
    a.block(kDof, 2 * kDof, kDof, l.nxi) = axi;
    // command to the lagged part: fi = bm Km x'' + Kc x' + Kk x
    const Eigen::MatrixXd cmd_x = l.bm * l.km * ax + one * l.kk;
    const Eigen::MatrixXd cmd_v = l.bm * l.km * av + one * l.kc;
    const Eigen::MatrixXd cmd_xi = l.bm * l.km * axi;
    for (int i = 0; i < static_cast<int>(l.used.size()); ++i) {
      const int r = 2 * kDof + i * l.ns;
      if (!homogeneous) a.block(r, 2 * kDof + i * l.ns, l.ns, l.ns) += l.aa;
      a.block(r, 0, l.ns, kDof) += l.bb * cmd_x.row(i) + one * l.by * l.sx.row(i);
      a.block(r, kDof, l.ns, kDof) += l.bb * cmd_v.row(i) + one * l.bv * l.sx.row(i);
      a.block(r, 2 * kDof, l.ns, l.nxi) += l.bb * cmd_xi.row(i);
    }
  }
  return a;
}

}  // namespace

Eigen::MatrixXd StateMatrix(const LateralMatrices& m, const ControlGains& g, const Actuator& act) {
  return AssembleA(MakeLoop(m, g, act), m.C, m.K, /*homogeneous=*/false);
}

namespace {

// The stroke-coupled actuator's direct track input (its stroke's track part
// su u) and its monitored outputs, added to a closed loop built by BuildClosedLoop.
void AddStrokeCoupling(const Loop& l, const Actuator& act, const Eigen::MatrixXd& minv,
                       ClosedLoop* cl) {
  const StrokeCoupledRealization& r = act.pneumatic;
  // x'' gets Meff^-1 Ds dy su u, and through the acceleration command bm Km x''
  // the actuator states too; the states see by su u + bv su u' directly.
  const Eigen::MatrixXd acc_u = minv * l.ds * (l.dy * l.su);  // kDof x 8
  cl->input_u[0].block(kDof, 0, kDof, kTrackInputs) = acc_u;
  for (int i = 0; i < static_cast<int>(l.used.size()); ++i) {
    const int row = 2 * kDof + i * l.ns;
    cl->input_u[0].block(row, 0, l.ns, kTrackInputs) +=
        l.bb * (l.bm * l.km.row(i) * acc_u) + l.by * l.su.row(i);
    cl->input_u[1].block(row, 0, l.ns, kTrackInputs) += l.bv * l.su.row(i);
    const int c = l.used[static_cast<size_t>(i)];
    cl->force_u.row(c) = l.dy * l.su.row(i);
    cl->gain_b.block(row, c, l.ns, 1) = r.b_flow;
    // Command and area: c_ xi + d_ fi + d__y y, fi = bm Km x'' + Kc x' + Kk x.
    const Eigen::RowVectorXd* cs[2] = {&r.c_cmd, &r.c_area};
    const double ds[2] = {r.d_cmd, r.d_area}, dys[2] = {r.d_cmd_y, r.d_area_y};
    for (int o = 0; o < 2; ++o) {
      const int e = 2 * o + c;  // kFrontValveCommand.. kRearValveArea
      cl->extra.block(e, 0, 1, kDof) = ds[o] * l.kk.row(i) + dys[o] * l.sx.row(i);
      cl->extra.block(e, kDof, 1, kDof) = ds[o] * l.kc.row(i);
      cl->extra.block(e, 2 * kDof + i * l.ns, 1, l.ns) = *cs[o];
      cl->extra_acc.row(e) = ds[o] * l.bm * l.km.row(i);
      cl->extra_u.row(e) = dys[o] * l.su.row(i);
      cl->noise_extra(e, c) = ds[o] * l.bm;
    }
  }
}

}  // namespace

ClosedLoop BuildClosedLoop(const LateralMatrices& m, const ControlGains& g, const Actuator& act) {
  const Loop l = MakeLoop(m, g, act);
  ClosedLoop cl;
  cl.a = AssembleA(l, m.C, m.K, /*homogeneous=*/false);
  const Eigen::Index n = cl.a.rows();
  // Track force q enters x'' through Meff^-1 and the lagged acceleration
  // command bm Km x'' through the actuator input.
  const Eigen::MatrixXd minv = l.meff_lu.solve(Eigen::MatrixXd::Identity(kDof, kDof));
  cl.b = Eigen::MatrixXd::Zero(n, kDof);
  cl.b.block(kDof, 0, kDof, kDof) = minv;
  for (int i = 0; i < static_cast<int>(l.used.size()); ++i)
    cl.b.block(2 * kDof + i * l.ns, 0, l.ns, kDof) += l.bb * (l.bm * l.km.row(i) * minv);
  // f0 = cxi xi + d (Kk x + Kc x') + dm Km x'' (+ dy y).
  cl.force = Eigen::MatrixXd::Zero(kChannels, n);
  cl.force_acc = Eigen::MatrixXd::Zero(kChannels, kDof);
  for (int i = 0; i < static_cast<int>(l.used.size()); ++i) {
    const int c = l.used[static_cast<size_t>(i)];
    cl.force.block(c, 0, 1, kDof) = l.d * l.kk.row(i) + l.dy * l.sx.row(i);
    cl.force.block(c, kDof, 1, kDof) = l.d * l.kc.row(i);
    if (l.nxi > 0) cl.force.block(c, 2 * kDof, 1, l.nxi) = l.cxi.row(i);
    cl.force_acc.row(c) = l.dm * l.km.row(i);
  }
  // A command noise nu enters where Km x'' does: directly (dm), through the
  // car as the force Ds dm nu (with its own acceleration feedback, cl.b), and
  // lagged (bm) into the actuator's states.
  cl.noise_b = Eigen::MatrixXd::Zero(n, 2);
  cl.noise_force = Eigen::MatrixXd::Zero(kChannels, 2);
  for (int i = 0; i < static_cast<int>(l.used.size()); ++i) {
    const int c = l.used[static_cast<size_t>(i)];
    if (c >= 2) continue;
    cl.noise_b.col(c) = cl.b * (l.dm * l.ds.col(i));
    if (l.ns > 0) cl.noise_b.block(2 * kDof + i * l.ns, c, l.ns, 1) += l.bm * l.bb;
    cl.noise_force(c, c) = l.dm;
  }
  if (l.coupled) {
    cl.stroke_coupled = true;
    cl.pressure_state = act.pneumatic.pressure_state;
    cl.spool_state = act.pneumatic.spool_state;
    for (auto& iu : cl.input_u) iu = Eigen::MatrixXd::Zero(n, kTrackInputs);
    cl.force_u = Eigen::MatrixXd::Zero(kChannels, kTrackInputs);
    cl.extra = Eigen::MatrixXd::Zero(kNumValveOutputs, n);
    cl.extra_acc = Eigen::MatrixXd::Zero(kNumValveOutputs, kDof);
    cl.extra_u = Eigen::MatrixXd::Zero(kNumValveOutputs, kTrackInputs);
    cl.gain_b = Eigen::MatrixXd::Zero(n, 2);
    cl.noise_extra = Eigen::MatrixXd::Zero(kNumValveOutputs, 2);
    AddStrokeCoupling(l, act, minv, &cl);
  }
  return cl;
}

StateMatrixOfSpeed::StateMatrixOfSpeed(const LateralMatrices& m, const ControlGains& g,
                                       const Actuator& act) {
  const Loop l = MakeLoop(m, g, act);
  a_fixed_ = AssembleA(l, m.c_fixed, m.K, /*homogeneous=*/false);
  a_inv_v_ = AssembleA(l, m.c_inv_v, Mat15::Zero(), /*homogeneous=*/true);
  a_v_ = AssembleA(l, m.c_v, Mat15::Zero(), /*homogeneous=*/true);
}

Eigen::MatrixXd StateMatrixOfSpeed::At(double v) const {
  RAILOPT_CHECK(v > 0.0 && std::isfinite(v), "speed must be > 0");
  return a_fixed_ + a_inv_v_ / v + a_v_ * v;
}

Eigen::MatrixXd StateMatrixOfSpeed::DerivativeAt(double v) const {
  RAILOPT_CHECK(v > 0.0 && std::isfinite(v), "speed must be > 0");
  return a_v_ - a_inv_v_ / (v * v);
}

double SpectralAbscissa(const Eigen::MatrixXd& a) { return FastSpectralAbscissa(a); }

std::optional<std::vector<Mode>> OscillatoryModes(const LateralMatrices& m, const ControlGains& g,
                                                  const Actuator& act, double f_max_hz) {
  const Eigen::MatrixXd a = StateMatrix(m, g, act);
  if (!a.allFinite()) return std::nullopt;
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, true);
  if (es.info() != Eigen::Success) return std::nullopt;
  std::vector<Mode> modes;
  for (int i = 0; i < a.rows(); ++i) {
    const std::complex<double> lam = es.eigenvalues()(i);
    if (!(lam.imag() > 1e-9 * std::max(1.0, std::abs(lam)))) continue;
    Mode md;
    md.eigenvalue = lam;
    md.natural_frequency_hz = std::abs(lam) / kTwoPi;
    md.damped_frequency_hz = lam.imag() / kTwoPi;
    md.damping_ratio = -lam.real() / std::abs(lam);
    if (md.natural_frequency_hz >= f_max_hz) continue;
    double total = 0.0, best = -1.0;
    for (int k = 0; k < kDof; ++k) {
      const double e = m.M(k, k) * std::norm(es.eigenvectors()(k, i));
      total += e;
      if (e > best) {
        best = e;
        md.dominant_dof = k;
      }
    }
    md.dominant_share = total > 0.0 ? best / total : 0.0;
    modes.push_back(md);
  }
  std::sort(modes.begin(), modes.end(), [](const Mode& x, const Mode& y) {
    return x.natural_frequency_hz < y.natural_frequency_hz;
  });
  return modes;
}

bool CriticalSpeedOptions::IsValid(std::string* error) const {
  if (!(v_min_mph > 0.0 && v_max_mph > v_min_mph && growth > 1.0 && tolerance_mph > 0.0)) {
    if (error) *error = "critical speed search needs 0 < v_min < v_max, growth > 1, tolerance > 0";
    return false;
  }
  return true;
}

namespace {

// Bracket: geometric scan up from a stable [*lo, *a_lo] (the lowest unstable
// speed is wanted, so an instability window above v_min must not be stepped
// over; `growth` bounds the narrowest window that can be missed). False when
// the car is stable up to v_max; else [*lo, *hi] holds the crossing, *lo
// stable (a <= 0) and *hi unstable (a > 0).
template <class Abscissa>
bool BracketCrossing(Abscissa& abscissa, const CriticalSpeedOptions& o, double* lo, double* a_lo,
                     double* hi, double* a_hi) {
  *hi = *lo;
  *a_hi = *a_lo;
  for (;;) {
    *lo = *hi;
    *a_lo = *a_hi;
    if (*lo >= o.v_max_mph) return false;  // stable throughout
    *hi = std::min(*lo * o.growth, o.v_max_mph);
    *a_hi = abscissa(*hi);
    if (*a_hi > 0.0) return true;
  }
}

// Brent's method on [lo (stable, a <= 0), hi (unstable, a > 0)]. b is the
// latest iterate, c the end of the bracket opposite to b, a the previous b.
// It stops when the bracket [b, c] is narrower than the tolerance, so the
// result (its unstable end, returned) is within the tolerance of the crossing.
template <class Abscissa>
double BrentCrossing(Abscissa& abscissa, const CriticalSpeedOptions& o, double lo, double a_lo,
                     double hi, double a_hi) {
  double a = lo, fa = a_lo, b = hi, fb = a_hi, c = a, fc = fa;
  double d = b - a, e = d;
  for (int iter = 0; iter < 200; ++iter) {
    if ((fb > 0.0) == (fc > 0.0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {  // b is the better estimate
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    if (std::abs(c - b) <= o.tolerance_mph) break;
    // Steps are at least tol1 long so that a converging iterate straddles
    // the crossing and closes the bracket in one more evaluation.
    const double tol1 = 0.45 * o.tolerance_mph;
    const double xm = 0.5 * (c - b);
    if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
      // Inverse quadratic interpolation (secant when only two points).
      double p, q;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, rr = fb / fc;
        p = s * (2.0 * xm * qq * (qq - rr) - (b - a) * (rr - 1.0));
        q = (qq - 1.0) * (rr - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      const double min1 = 3.0 * xm * q - std::abs(tol1 * q), min2 = std::abs(e * q);
      if (2.0 * p < std::min(min1, min2)) {
        e = d;  // accept the interpolation
        d = p / q;
      } else {
        d = xm;  // bisection
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol1 ? d : (xm > 0.0 ? tol1 : -tol1);
    fb = abscissa(b);
  }
  return fb > 0.0 ? b : c;  // the unstable end
}

}  // namespace

CriticalSpeedResult FindCriticalSpeedOfAbscissa(const std::function<double(double)>& abscissa_at,
                                                const CriticalSpeedOptions& o) {
  std::string why;
  RAILOPT_CHECK(o.IsValid(&why), why);
  const double mph = units::kInPerSecPerMph;
  CriticalSpeedResult r;
  auto abscissa = [&](double v_mph) {
    core::CheckDeadline();
    ++r.evaluations;
    return abscissa_at(v_mph * mph);
  };
  double lo = o.v_min_mph;
  double a_lo = abscissa(lo);
  if (a_lo > 0.0) {
    r.found = true;
    r.unstable_at_min = true;
    r.speed_mph = lo;
    return r;
  }
  double hi = 0.0, a_hi = 0.0;
  if (!BracketCrossing(abscissa, o, &lo, &a_lo, &hi, &a_hi)) return r;
  r.found = true;
  r.speed_mph = BrentCrossing(abscissa, o, lo, a_lo, hi, a_hi);
  return r;
}

CriticalSpeedResult FindCriticalSpeed(const std::function<Eigen::MatrixXd(double)>& matrix_at,
                                      const CriticalSpeedOptions& o) {
  return FindCriticalSpeedOfAbscissa([&](double v) { return SpectralAbscissa(matrix_at(v)); }, o);
}

CriticalSpeedResult CriticalSpeed(const VehicleParameters& p, const ModelOptions& mo, double cv,
                                  double ca, const Actuator& act, const CriticalSpeedOptions& o) {
  // The gains depend on geometry only, not on speed; C(v) is affine in 1/v
  // and v, so one assembly serves every speed.
  const LateralMatrices m0 = AssembleLateral(p, units::kInPerSecPerMph * 100.0, mo);
  const ControlGains g = LocalController(m0, cv, ca);
  const StateMatrixOfSpeed a_of_v(m0, g, act);
  if (o.method == CriticalSpeedMethod::kContinuation)
    return FindCriticalSpeedByContinuation(a_of_v, o);
  return FindCriticalSpeedOfAbscissa([&](double v) { return SpectralAbscissa(a_of_v.At(v)); }, o);
}

}  // namespace railopt::vehicle
