#include <railopt/pneumatic/linear_actuator.h>

#include <cmath>
#include <limits>

#include "actuator_checks.h"
#include <railopt/core/error.h>
#include <railopt/core/units.h>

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
  cap_ = geometry.cap();
  head_ = o_.gas.R * o_.supply.temperature / o_.gas.g;
}

ActuatorGains LinearActuator::SmallSignalGains() const { return WithValveGain(1.0); }

ActuatorGains LinearActuator::WithValveGain(double valve_gain) const {
  return {valve_gain, op_.flow_gain(), 0.0, op_.pressure};
}

ActuatorStateSpace LinearActuator::Realize(const ActuatorGains& g) const {
  RAILOPT_CHECK(g.valve_gain > 0.0 && g.valve_gain <= 1.0, "valve equivalent gain in (0, 1]");
  RAILOPT_CHECK(g.flow_gain > 0.0 && g.leak <= 0.0 && g.pressure > o_.supply.exhaust_pressure &&
                    g.pressure < o_.supply.supply_pressure,
                "actuator gains: flow gain > 0, leak <= 0, pressure within the supply's");
  const double n = o_.polytropic_n;
  // p_d' = kappa A + ell p_d - beta y' (eq 4.4.8, both chambers, G = K_q A + K_p p_d).
  const double kappa = 2.0 * n * head_ * g.flow_gain / v0_;
  const double ell = 2.0 * n * head_ * g.leak / v0_;
  const double beta = 2.0 * n * g.pressure * avo_ / v0_;
  const double ks = 2.0 * cap_ * g.pressure;  // dF/dy of eq 4.4.1 with eq 4.5.6
  // Measured force = c_m p_d + gamma y.
  const double gamma = o_.feedback == ForceFeedback::kLoadCell ? ks : 0.0;
  const double kf = o_.kf, valve_gain = g.valve_gain;
  const bool lagged = !instantaneous_valve();
  const int ns = lagged ? 2 : 1;
  ActuatorStateSpace ss;
  ss.a = Eigen::MatrixXd::Zero(ns, ns);
  ss.b_cmd = ss.b_y = ss.b_v = ss.b_flow = Eigen::VectorXd::Zero(ns);
  ss.c = ss.c_cmd = ss.c_area = Eigen::RowVectorXd::Zero(ns);
  ss.c(0) = apo_;
  ss.d_y = ks;
  ss.c_cmd(0) = -kf * apo_;
  ss.d_cmd = kf;
  ss.d_cmd_y = -kf * gamma;
  ss.a(0, 0) = ell;
  ss.b_v(0) = -beta;
  ss.b_flow(0) = kappa;
  if (lagged) {
    const double wv = kTwoPi * o_.valve.bandwidth_hz;
    // s' = w_v (cmd - s), p_d' = kappa N s + ell p_d - beta y'.
    ss.a(0, 1) = kappa * valve_gain;
    ss.a(1, 0) = wv * ss.c_cmd(0);
    ss.a(1, 1) = -wv;
    ss.b_cmd(1) = wv * ss.d_cmd;
    ss.b_y(1) = wv * ss.d_cmd_y;
    ss.c_area(1) = valve_gain;
  } else {
    // A = N cmd: p_d' = kappa N cmd + ell p_d - beta y'.
    ss.a(0, 0) += kappa * valve_gain * ss.c_cmd(0);
    ss.b_cmd(0) = kappa * valve_gain * ss.d_cmd;
    ss.b_y(0) = kappa * valve_gain * ss.d_cmd_y;
    ss.c_area = valve_gain * ss.c_cmd;
    ss.d_area = valve_gain * ss.d_cmd;
    ss.d_area_y = valve_gain * ss.d_cmd_y;
  }
  return ss;
}

PressureInjection LinearActuator::InjectionAt(const ActuatorGains& g) const {
  const double n = o_.polytropic_n, to_rate = 2.0 * n * head_ / v0_;
  const double kappa0 = to_rate * op_.flow_gain(), kappa = to_rate * g.flow_gain;
  const double ell = to_rate * g.leak;
  const double beta0 = 2.0 * n * op_.pressure * avo_ / v0_,
               beta = 2.0 * n * g.pressure * avo_ / v0_;
  // With load-cell feedback the loop measures F = A_po p_d + k_s(P_m) y; the
  // pressure state p = p_d + c y, c = dk_s / A_po, keeps the small-signal
  // loop's force row A_po p + k_s(P_0) y exact. p' = kappa N a + ell (p - c y)
  // - (beta - c) y'; less the small-signal kappa_0 a - beta_0 y'.
  const double c = o_.feedback == ForceFeedback::kLoadCell
                       ? 2.0 * cap_ * (g.pressure - op_.pressure) / apo_
                       : 0.0;
  PressureInjection inj;
  inj.alpha = kappa * g.valve_gain / kappa0 - 1.0;
  inj.lambda = ell / kappa0;
  inj.nu = -ell * c / kappa0;
  inj.mu = -(beta - beta0 - c) / kappa0;
  inj.stiffness_shift = c;
  return inj;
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

Cx LinearActuator::CommandResponse(double w, const ActuatorGains& gains) const {
  const ActuatorStateSpace ss = Realize(gains);
  return ForceResponse(ss, w, ss.b_cmd.cast<Cx>(), 0.0);
}

Cx LinearActuator::StrokeImpedance(double w, const ActuatorGains& gains) const {
  const ActuatorStateSpace ss = Realize(gains);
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

double LinearActuator::BandwidthHz(const ActuatorGains& gains) const {
  const ActuatorStateSpace ss = Realize(gains);
  const Eigen::VectorXcd b = ss.b_cmd.cast<Cx>();
  return MinusThreeDecibelHz(
      [&](double f) { return std::abs(ForceResponse(ss, kTwoPi * f, b, 0.0)); });
}

double LinearActuator::LoopDampingRatio(const ActuatorGains& gains) const {
  const Eigen::MatrixXd a = Realize(gains).a;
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

Cx LinearActuator::ValveLoopGain(double w, const ActuatorGains& g) const {
  const double to_rate = 2.0 * o_.polytropic_n * head_ / v0_;
  const Cx jw(0.0, w);
  const Cx lag =
      instantaneous_valve() ? Cx(1.0) : 1.0 / (1.0 + jw / (kTwoPi * o_.valve.bandwidth_hz));
  // p_d' = kappa N A + ell p_d; F_meas = A_po p_d (with the stroke held); cmd = -k_f F_meas.
  return o_.kf * apo_ * to_rate * g.flow_gain * g.valve_gain * lag / (jw - to_rate * g.leak);
}

double LinearActuator::StrokeDamping(double f_hz, const ActuatorGains& gains) const {
  const double w = kTwoPi * f_hz;
  return -StrokeImpedance(w, gains).imag() / w;
}

ValveStatistics LinearActuator::Statistics(double rms_command, double rms_linear_area,
                                           double n_gain, double supply_gain) const {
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
  // Supply flow: the filling chamber's orifice, fill_gain |A| about the
  // small-signal point (to first order the pressure perturbation's correlation
  // with |A| vanishes by symmetry), or the gain averaged over the chambers'
  // pressures (flow_statistics.h).
  st.mean_supply_flow = (supply_gain > 0.0 ? supply_gain : op_.fill_gain) * st.mean_abs_area;
  return st;
}

}  // namespace railopt::pneumatic
