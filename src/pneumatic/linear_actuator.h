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
//   s'   = w_v (N cmd - s),  A = s           (A = N cmd when the valve is instantaneous)
//   p_d' = (2 n / V_0) (H K_q A - P_0 A_vo y')
// H = R T / g, K_q the orifice's weight-flow gain per unit area and N the
// equivalent gain of the area saturation (1 = small signal). Every gain comes
// from the nonlinear engine's own ServoValve (no second copy of the orifice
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

// State space in this file's convention:
//   xi' = a xi + b_cmd F_des + b_y y + b_v y'
//   F   = c xi + d_y y
//   cmd = c_cmd xi + d_cmd F_des + d_cmd_y y        (commanded area, in^2)
//   A   = c_area xi + d_area F_des + d_area_y y      (effective area, in^2)
struct ActuatorStateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b_cmd, b_y, b_v;
  // Where the equivalent gain N enters: xi' holds N b_area cmd (the rest of
  // xi' does not depend on N).
  Eigen::VectorXd b_area;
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

  // Realization with the saturation's equivalent gain N in (0, 1].
  ActuatorStateSpace Realize(double valve_gain = 1.0) const;

  // F / F_des with the stroke held (y = 0), at w rad/s.
  std::complex<double> CommandResponse(double omega, double valve_gain = 1.0) const;
  // F / y with F_des = 0 (the actuator's passive impedance; lbf/in), at w rad/s.
  std::complex<double> StrokeImpedance(double omega, double valve_gain = 1.0) const;
  // -3 dB frequency of |CommandResponse| relative to its value at 1e-3 Hz (the
  // first crossing, Hz; MinusThreeDecibelHz).
  double BandwidthHz(double valve_gain = 1.0) const;
  // Smallest damping ratio of the force loop's poles with the stroke held
  // (1 for a real pole): the lightly damped loop resonance a spool lag adds.
  double LoopDampingRatio(double valve_gain = 1.0) const;
  // Equivalent viscous damping of the stroke impedance at f_hz: -Im(F/y) / w,
  // lb-s/in (positive: the force opposes the stroke velocity).
  double StrokeDamping(double f_hz, double valve_gain = 1.0) const;

  // Statistics for a commanded area of rms `rms_command` (in^2) whose lagged,
  // linear area has rms `rms_linear_area` (= N rms_command with an
  // instantaneous valve).
  ValveStatistics Statistics(double rms_command, double rms_linear_area, double valve_gain) const;

 private:
  LinearActuatorOptions o_;
  ActuatorOperatingPoint op_;
  double v0_ = 0.0;   // chamber volume at zero stroke, in^3
  double avo_ = 0.0;  // dV/dy, in^2
  double apo_ = 0.0;  // piston area, in^2
  double ks_ = 0.0;   // 2 C_ap P_0, lbf/in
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
