#include <railopt/pneumatic/linear_actuator.h>

#include <cmath>
#include <limits>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/pneumatic/actuator_checks.h>

namespace railopt::pneumatic {
namespace {
using units::kPi;
using units::kTwoPi;
using Cx = std::complex<double>;

// Weight flow into chamber a per unit of signed area, both chambers at p: the
// nonlinear engine's own valve. Flows are proportional to the area, so half
// the saturation area (inside the valve's linear range) gives the gain exactly.
double ChamberAFlowPerArea(const ServoValve& valve, double area_sign, double p) {
  const double probe = 0.5 * valve.options().max_area;
  return valve.Flows(area_sign * probe, p, p).w_a * area_sign / probe;
}
}  // namespace

bool LinearActuatorOptions::IsValid(std::string* error) const {
  if (valve.kind != ValveKind::kSpool) {
    if (error) *error = "the linearized actuator needs a spool valve";
    return false;
  }
  return internal::ValidActuatorParts(*this, error);
}

ActuatorOperatingPoint FindOperatingPoint(const ServoValve& valve, const SupplyConditions& s) {
  // fill(p) falls and vent(p) rises with p on (P_e, P_s): one root of their
  // difference (eqs 4.5.2-4.5.4 for the thesis flow; any flow model here).
  auto residual = [&](double p) {
    return ChamberAFlowPerArea(valve, 1.0, p) - ChamberAFlowPerArea(valve, -1.0, p);
  };
  double lo = s.exhaust_pressure * (1.0 + 1e-12), hi = s.supply_pressure * (1.0 - 1e-12);
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) > 0.0 ? lo : hi) = mid;
  }
  ActuatorOperatingPoint op;
  op.pressure = 0.5 * (lo + hi);
  op.fill_gain = ChamberAFlowPerArea(valve, 1.0, op.pressure);
  op.vent_gain = ChamberAFlowPerArea(valve, -1.0, op.pressure);
  return op;
}

double SaturationEquivalentGain(double limit, double sigma) {
  if (!(sigma > 0.0)) return 1.0;
  return std::erf(limit / (std::sqrt(2.0) * sigma));  // Bussgang: E[sat'(x)]
}

LinearActuator::LinearActuator(const LinearActuatorOptions& options) : o_(options) {
  std::string why;
  RAILOPT_CHECK(o_.IsValid(&why), why);
  const ServoValve valve(o_.valve, o_.supply, o_.gas, Failure::kNone);
  op_ = FindOperatingPoint(valve, o_.supply);
  const Actuator geometry(o_.geometry);
  v0_ = geometry.v0();
  avo_ = geometry.avo();
  apo_ = geometry.apo();
  ks_ = 2.0 * geometry.cap() * op_.pressure;  // dF/dy of eq 4.4.1 with eq 4.5.6
}

ActuatorStateSpace LinearActuator::Realize(double n_gain) const {
  RAILOPT_CHECK(n_gain > 0.0 && n_gain <= 1.0, "valve equivalent gain in (0, 1]");
  const double head = o_.gas.R * o_.supply.temperature / o_.gas.g;  // H
  const double n = o_.polytropic_n;
  // p_d' = kappa A - beta y' (eq 4.4.8, both chambers).
  const double kappa = 2.0 * n * head * op_.flow_gain() / v0_;
  const double beta = 2.0 * n * op_.pressure * avo_ / v0_;
  // Measured force = c_m p_d + gamma y.
  const double gamma = o_.feedback == ForceFeedback::kLoadCell ? ks_ : 0.0;
  const double kf = o_.kf;
  const bool lagged = !instantaneous_valve();
  const int ns = lagged ? 2 : 1;
  ActuatorStateSpace ss;
  ss.a = Eigen::MatrixXd::Zero(ns, ns);
  ss.b_cmd = ss.b_y = ss.b_v = ss.b_area = Eigen::VectorXd::Zero(ns);
  ss.c = ss.c_cmd = ss.c_area = Eigen::RowVectorXd::Zero(ns);
  ss.c(0) = apo_;
  ss.d_y = ks_;
  ss.c_cmd(0) = -kf * apo_;
  ss.d_cmd = kf;
  ss.d_cmd_y = -kf * gamma;
  ss.b_v(0) = -beta;
  if (lagged) {
    const double wv = kTwoPi * o_.valve.bandwidth_hz;
    // s' = w_v (N cmd - s), p_d' = kappa s - beta y'.
    ss.a(0, 1) = kappa;
    ss.a(1, 0) = wv * n_gain * ss.c_cmd(0);
    ss.a(1, 1) = -wv;
    ss.b_cmd(1) = wv * n_gain * ss.d_cmd;
    ss.b_y(1) = wv * n_gain * ss.d_cmd_y;
    ss.c_area(1) = 1.0;
    ss.b_area(1) = wv;
  } else {
    // A = N cmd: p_d' = kappa N cmd - beta y'.
    ss.a(0, 0) = kappa * n_gain * ss.c_cmd(0);
    ss.b_cmd(0) = kappa * n_gain * ss.d_cmd;
    ss.b_y(0) = kappa * n_gain * ss.d_cmd_y;
    ss.b_area(0) = kappa;
    ss.c_area = n_gain * ss.c_cmd;
    ss.d_area = n_gain * ss.d_cmd;
    ss.d_area_y = n_gain * ss.d_cmd_y;
  }
  return ss;
}

namespace {
// c (jw I - a)^-1 (b_in) + direct, for a realization's force output.
Cx ForceResponse(const ActuatorStateSpace& ss, double w, const Eigen::VectorXcd& b_in, Cx direct) {
  const int n = ss.num_states();
  const Cx jw(0.0, w);
  if (n == 1) return ss.c(0) * b_in(0) / (jw - ss.a(0, 0)) + direct;
  if (n == 2) {  // (jw I - A)^-1 by its adjugate: the bandwidth search calls this ~100 times
    const Cx z00 = jw - ss.a(0, 0), z11 = jw - ss.a(1, 1), z01 = -ss.a(0, 1), z10 = -ss.a(1, 0);
    const Cx x0 = z11 * b_in(0) - z01 * b_in(1), x1 = z00 * b_in(1) - z10 * b_in(0);
    return (ss.c(0) * x0 + ss.c(1) * x1) / (z00 * z11 - z01 * z10) + direct;
  }
  const Eigen::MatrixXcd z = jw * Eigen::MatrixXcd::Identity(n, n) - ss.a.cast<Cx>();
  const Eigen::VectorXcd x = z.partialPivLu().solve(b_in);
  return (ss.c.cast<Cx>() * x)(0) + direct;
}
}  // namespace

Cx LinearActuator::CommandResponse(double w, double n_gain) const {
  const ActuatorStateSpace ss = Realize(n_gain);
  return ForceResponse(ss, w, ss.b_cmd.cast<Cx>(), 0.0);
}

Cx LinearActuator::StrokeImpedance(double w, double n_gain) const {
  const ActuatorStateSpace ss = Realize(n_gain);
  const Eigen::VectorXcd b = ss.b_y.cast<Cx>() + Cx(0.0, w) * ss.b_v.cast<Cx>();
  return ForceResponse(ss, w, b, ss.d_y);
}

double MinusThreeDecibelHz(const std::function<double(double)>& magnitude) {
  const double ref = magnitude(1e-3);
  if (!(ref > 0.0)) return 0.0;
  const double target = ref / std::sqrt(2.0);
  double lo = 1e-3;
  for (int i = 1; i <= 11 * 8; ++i) {
    const double f = 1e-3 * std::pow(10.0, i / 8.0);
    if (magnitude(f) < target) {
      double hi = f;
      for (int k = 0; k < 40; ++k) {
        const double mid = std::sqrt(lo * hi);
        (magnitude(mid) < target ? hi : lo) = mid;
      }
      return std::sqrt(lo * hi);
    }
    lo = f;
  }
  return std::numeric_limits<double>::infinity();
}

double LinearActuator::BandwidthHz(double n_gain) const {
  const ActuatorStateSpace ss = Realize(n_gain);
  const Eigen::VectorXcd b = ss.b_cmd.cast<Cx>();
  return MinusThreeDecibelHz(
      [&](double f) { return std::abs(ForceResponse(ss, kTwoPi * f, b, 0.0)); });
}

double LinearActuator::LoopDampingRatio(double n_gain) const {
  const Eigen::MatrixXd a = Realize(n_gain).a;
  Eigen::VectorXcd poles;
  if (a.rows() == 2) {  // the spool-lagged loop: lambda = m +- sqrt(m^2 - det)
    const double m = 0.5 * a.trace(), det = a.determinant();
    const Cx root = std::sqrt(Cx(m * m - det, 0.0));
    poles = Eigen::Vector2cd(m + root, m - root);
  } else {
    poles = a.eigenvalues();
  }
  double zeta = 1.0;
  for (const Cx& p : poles)
    if (std::abs(p) > 0.0) zeta = std::min(zeta, -p.real() / std::abs(p));
  return zeta;
}

double LinearActuator::StrokeDamping(double f_hz, double n_gain) const {
  const double w = kTwoPi * f_hz;
  return -StrokeImpedance(w, n_gain).imag() / w;
}

ValveStatistics LinearActuator::Statistics(double rms_command, double rms_linear_area,
                                           double n_gain) const {
  ValveStatistics st;
  const double a = o_.valve.max_area;
  double rms_sat = 0.0, mean_abs_sat = 0.0;
  if (rms_command > 0.0) {
    // Clipped zero-mean Gaussian of rms sigma at +-a.
    const double sigma = rms_command, u = a / (std::sqrt(2.0) * sigma);
    const double inside = std::erf(u), tail = std::erfc(u);
    const double density = std::exp(-u * u);
    const double ms =
        sigma * sigma * (inside - std::sqrt(2.0 / kPi) * (a / sigma) * density) + a * a * tail;
    rms_sat = std::sqrt(std::max(0.0, ms));
    mean_abs_sat = sigma * std::sqrt(2.0 / kPi) * (1.0 - density) + a * tail;
    st.saturation_fraction = tail;
  }
  // The spool lag scales the saturated area as it scales the linear one.
  const double lag_ratio = rms_command > 0.0 && n_gain > 0.0
                               ? std::min(1.0, rms_linear_area / (n_gain * rms_command))
                               : 1.0;
  st.rms_area = rms_sat * lag_ratio;
  st.mean_abs_area = mean_abs_sat * lag_ratio;
  // Supply flow: the filling chamber's orifice, fill_gain |A| (to first order:
  // the pressure perturbation's correlation with |A| vanishes by symmetry).
  st.mean_supply_flow = op_.fill_gain * st.mean_abs_area;
  return st;
}

}  // namespace railopt::pneumatic
