// The pneumatic actuator with its force loop and spool servovalve, linearized
// about its operating point (sections 4.4-4.5), for frequency-domain models:
// the 15-DOF car (vehicle/) and the linear single mass.
//
// Sign convention of this file (AIRMASS.FOR's): stroke y = carbody minus truck
// (in), force F on the carbody (lbf), desired force F_des. Small-signal states
//   p_d = P_a - P_b (psi)          chamber pressure difference
//   s   (in^2, only with a finite valve bandwidth)   spool effective area
// and, from eqs 4.4.1, 4.4.8 and 4.5.6-4.5.7 at stroke 0, P_a = P_b = P_0:
//   F    = A_po p_d + k_s y,                 k_s = 2 C_ap P_0
//   e    = F_des - F_meas,                   F_meas = F (load cell) or A_po p_d
//   cmd  = k_f e                             (commanded area, before saturation)
//   s'   = w_v (cmd - s),  A = N s             (A = N cmd when the valve is instantaneous)
//   p_d' = (2 n / V_0) (H (K_q A + K_p p_d) - P_0 A_vo y')
// H = R T / g, K_q the orifice's weight-flow gain per unit area and N the
// equivalent gain of the area saturation (1 = small signal); s is the spool's
// unit-gain response to the command. About the small-signal point K_p = 0 and
// P_0 is eqs 4.5.2-4.5.4's pressure; the statistical linearization
// (ActuatorGains) replaces K_q, K_p and P_0 by their averages over the
// chambers' Gaussian pressures (flow_statistics.h). Every gain comes from the
// nonlinear engine's own ServoValve (no second copy of the orifice
// equations): docs/full-car-pneumatic.md derives the model and its limits.
#pragma once

#include <complex>
#include <functional>
#include <string>

#include <Eigen/Dense>

#include <railopt/pneumatic/chamber.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {

struct LinearActuatorOptions {
  ActuatorGeometry geometry;
  double polytropic_n = 1.4;  // n of eq 4.4.8, [1, 1.4]
  GasProperties gas;
  SupplyConditions supply;
  ValveOptions valve;  // spool valve: max_area, flow_model, bandwidth_hz (0 = instantaneous)
  ForceFeedback feedback = ForceFeedback::kLoadCell;
  double kf = 0.0003;  // force-loop gain, in^2/lbf >= 0
  bool IsValid(std::string* error) const;
};

// The operating point: stroke 0, zero valve area, both chambers at the pressure
// at which a chamber's fill and vent flows per unit area are equal (eqs
// 4.5.2-4.5.4). There the equivalent linearization of the valve's kink is
// self-consistent: the kink's rectified part (fill minus vent gain times |A|)
// has zero mean only at this pressure, so any other mean pressure drifts to it.
struct ActuatorOperatingPoint {
  double pressure = 0.0;   // P_0, psia
  double fill_gain = 0.0;  // supply -> chamber weight flow per unit area at P_0, lbf/s/in^2
  double vent_gain = 0.0;  // chamber -> exhaust, lbf/s/in^2
  // Equivalent (Gaussian and describing-function) gain of the kink W = fill A
  // (A > 0), vent A (A < 0): their mean, at any amplitude.
  double flow_gain() const { return 0.5 * (fill_gain + vent_gain); }
};

// What the linearization of an actuator is about: its valve's equivalent gain
// and its flows, small-signal (LinearActuator::SmallSignalGains()) or averaged
// over the chambers' Gaussian pressures (docs/full-car-pneumatic.md, "Chamber
// pressures").
struct ActuatorGains {
  double valve_gain = 1.0;  // N in (0, 1]
  double flow_gain = 0.0;   // K_q: (W_a - W_b) / 2 per unit area, lbf/s/in^2 > 0
  double leak = 0.0;        // K_p: (W_a - W_b) / 2 per psi of p_d, lbf/s/psi <= 0
  double pressure = 0.0;    // P_m: the chambers' mean pressure, psia
};

// The injection into the pressure state of the loop realized at the small-
// signal gains that turns it into the loop at other gains:
//   p' += kappa_0 (alpha a + lambda p + nu y + mu y'),
// a the valve's unit-gain area (the command, or the spool's lagged command), y
// the stroke, kappa_0 the small-signal p' per unit area and p the pressure
// state p_d + (dk_s / A_po) y, which carries the area-change stiffness's
// change dk_s = 2 C_ap (P_m - P_0) (with load-cell feedback; with pressure
// feedback dk_s is left out: docs/full-car-pneumatic.md).
struct PressureInjection {
  double alpha = 0.0, lambda = 0.0, nu = 0.0, mu = 0.0;
  double stiffness_shift = 0.0;  // dk_s / A_po, psi per in: p_d = p - stiffness_shift y
};

// State space in this file's convention:
//   xi' = a xi + b_cmd F_des + b_y y + b_v y'
//   F   = c xi + d_y y
//   cmd = c_cmd xi + d_cmd F_des + d_cmd_y y        (commanded area, in^2)
//   A   = c_area xi + d_area F_des + d_area_y y      (effective area, in^2)
// xi = [p_d] with an instantaneous valve, [p_d, s] with a spool lag.
struct ActuatorStateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b_cmd, b_y, b_v;
  // The pressure state's flow per unit area (kappa at p_d'): the column
  // through which the linearization's injections enter (PressureInjection).
  Eigen::VectorXd b_flow;
  Eigen::RowVectorXd c, c_cmd, c_area;
  double d_y = 0.0, d_cmd = 0.0, d_cmd_y = 0.0, d_area = 0.0, d_area_y = 0.0;
  int num_states() const { return static_cast<int>(a.rows()); }
};

// Valve statistics of a zero-mean Gaussian commanded area through the
// saturation (and the spool lag), and the mean flow they draw from the supply.
struct ValveStatistics {
  double rms_area = 0.0;             // effective area, in^2
  double mean_abs_area = 0.0;        // E|A|, in^2
  double saturation_fraction = 0.0;  // P(|cmd| > max_area)
  double mean_supply_flow = 0.0;     // weight flow, lbf/s: fill_gain E|A|
};

class LinearActuator {
 public:
  // Options must be valid (checked).
  explicit LinearActuator(const LinearActuatorOptions& options);

  const ActuatorOperatingPoint& operating_point() const { return op_; }
  const LinearActuatorOptions& options() const { return o_; }
  bool instantaneous_valve() const { return !(o_.valve.bandwidth_hz > 0.0); }

  // The small-signal point: N = 1, the flows and pressure of operating_point().
  ActuatorGains SmallSignalGains() const;
  // The same with the valve's equivalent gain N in (0, 1].
  ActuatorGains WithValveGain(double valve_gain) const;

  // Realization at `gains` (N in (0, 1], K_q > 0, K_p <= 0, P_m in (P_e, P_s)).
  ActuatorStateSpace Realize(const ActuatorGains& gains) const;
  ActuatorStateSpace Realize(double valve_gain = 1.0) const {
    return Realize(WithValveGain(valve_gain));
  }
  // The injection that turns the small-signal realization into the one at `gains`.
  PressureInjection InjectionAt(const ActuatorGains& gains) const;

  // F / F_des with the stroke held (y = 0), at w rad/s.
  std::complex<double> CommandResponse(double omega, const ActuatorGains& gains) const;
  std::complex<double> CommandResponse(double omega, double valve_gain = 1.0) const {
    return CommandResponse(omega, WithValveGain(valve_gain));
  }
  // F / y with F_des = 0 (the actuator's passive impedance; lbf/in), at w rad/s.
  std::complex<double> StrokeImpedance(double omega, const ActuatorGains& gains) const;
  std::complex<double> StrokeImpedance(double omega, double valve_gain = 1.0) const {
    return StrokeImpedance(omega, WithValveGain(valve_gain));
  }
  // -3 dB frequency of |CommandResponse| relative to its value at 1e-3 Hz (the
  // first crossing, Hz; MinusThreeDecibelHz).
  double BandwidthHz(const ActuatorGains& gains) const;
  double BandwidthHz(double valve_gain = 1.0) const {
    return BandwidthHz(WithValveGain(valve_gain));
  }
  // Smallest damping ratio of the force loop's poles with the stroke held
  // (1 for a real pole): the lightly damped loop resonance a spool lag adds.
  double LoopDampingRatio(const ActuatorGains& gains) const;
  // The force loop's open-loop gain broken at the valve with the stroke held:
  // area -> p_d -> measured force -> k_f -> (spool lag) -> area, at w rad/s.
  std::complex<double> ValveLoopGain(double omega, const ActuatorGains& gains) const;
  // Equivalent viscous damping of the stroke impedance at f_hz: -Im(F/y) / w,
  // lb-s/in (positive: the force opposes the stroke velocity).
  double StrokeDamping(double f_hz, const ActuatorGains& gains) const;

  // Statistics for a commanded area of rms `rms_command` (in^2) whose lagged,
  // linear area has rms `rms_linear_area` (= N rms_command with an
  // instantaneous valve); the supply delivers `supply_gain` (lbf/s/in^2) per
  // unit of mean absolute area (0: the small-signal fill gain).
  ValveStatistics Statistics(double rms_command, double rms_linear_area, double valve_gain,
                             double supply_gain = 0.0) const;

 private:
  LinearActuatorOptions o_;
  ActuatorOperatingPoint op_;
  double v0_ = 0.0;    // chamber volume at zero stroke, in^3
  double avo_ = 0.0;   // dV/dy, in^2
  double apo_ = 0.0;   // piston area, in^2
  double cap_ = 0.0;   // dA_p/dy of eq 4.5.6, in^2/in: k_s = 2 C_ap P_m
  double head_ = 0.0;  // H = R T_s / g, in
};

// The operating point of a valve on a chamber (docs/full-car-pneumatic.md).
ActuatorOperatingPoint FindOperatingPoint(const ServoValve& valve, const SupplyConditions& supply);

// First frequency (Hz) at which magnitude(f) falls below 1/sqrt 2 of
// magnitude(1e-3 Hz): a scan of 8 points a decade to 1e8 Hz, then bisection
// in log f (relative accuracy 1e-12). +inf when it never does; 0 when
// magnitude(1e-3) is 0.
double MinusThreeDecibelHz(const std::function<double(double f_hz)>& magnitude);

// Equivalent (statistical) gain of a saturation at +-limit for a zero-mean
// Gaussian input of rms sigma: E[x sat(x)] / E[x^2] = erf(limit / (sqrt 2 sigma)).
double SaturationEquivalentGain(double limit, double sigma);

}  // namespace railopt::pneumatic
