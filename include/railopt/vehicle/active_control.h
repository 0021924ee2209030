// Active control of thesis Appendix B in general form and the actuator
// dynamics of section 3.3.
//
//   f_i = Km x'' + Kc x' + Kk x                          (eq 3.4.3)
//   f0(jw) = TF(jw) f_i(jw)                              (eq 3.4.4)
//
// A causal actuator lags the whole command, the acceleration term included.
// The printed eq 3.4.5 applies TF to Kc and Kk only; that form is available as
// `lag_acceleration_feedback = false` for the reproduction investigation only
// (it is not causal: the acceleration feedback then acts without lag).
#pragma once

#include <complex>
#include <span>
#include <string>
#include <vector>

#include <railopt/core/enum_names.h>
#include <railopt/vehicle/lateral_model.h>
#include <railopt/vehicle/sensor_chain.h>

namespace railopt::vehicle {

using Gain = Eigen::Matrix<double, kChannels, kDof>;

struct ControlGains {
  Gain km = Gain::Zero();  // acceleration feedback, lbf per in/s^2 (torque rows lbf-in per ..)
  Gain kc = Gain::Zero();  // velocity feedback, lbf per in/s
  Gain kk = Gain::Zero();  // displacement feedback, lbf per in
  bool IsZero() const { return km.isZero(0.0) && kc.isZero(0.0) && kk.isZero(0.0); }
  // True when channel `c` has any nonzero gain.
  bool ChannelUsed(int c) const;
};

// The local ride controller of section 3.2: the total lateral force on truck k
// F_k = cv * v_cl,k + ca * a_cl,k from an accelerometer on the carbody over
// truck k at secondary level (y_c +- l_s psi_c + h_cs phi_c). cv in lbf-s/in,
// ca in lbf-s^2/in. With D of Appendix B the carbody receives -F_k: positive
// gains are sky-hook damping and added inertia. (The printed Km, Kc carry the
// opposite sign, which with the printed D makes the loop unstable for positive
// gains; docs/vehicle.md.)
ControlGains LocalController(const LateralMatrices& m, double cv, double ca);

// A linear actuator that also responds to its own stroke (the linearized
// pneumatic actuator, pneumatic/linear_actuator.h), in this file's convention:
// command f_i and force f0 as in eq 3.4.3, y = the truck's secondary stroke
// (carbody minus truck, in):
//   xi' = a xi + b f_i + b_y y + b_v y',   f0 = c xi + d f_i + d_y y,
// with two monitored outputs of the same form (c_.. xi + d_.. f_i + d_.._y y):
// the valve's commanded area and its effective area (in^2).
struct StrokeCoupledRealization {
  Eigen::MatrixXd a;
  Eigen::VectorXd b, b_y, b_v;
  // The pressure state's flow per unit area: where the pneumatic car's
  // linearization injects (pneumatic::PressureInjection).
  Eigen::VectorXd b_flow;
  Eigen::RowVectorXd c, c_cmd, c_area;
  double d = 0.0, d_y = 0.0, d_cmd = 0.0, d_cmd_y = 0.0, d_area = 0.0, d_area_y = 0.0;
  // Where the chamber pressure difference and the spool's lagged area sit
  // among the states (-1: an instantaneous spool).
  int pressure_state = 0;
  int spool_state = -1;
};

// The realization with `filter` between the command f_i and its input (the
// filter's states first): what the sensor chain adds in front of a pneumatic
// actuator.
StrokeCoupledRealization WithCommandFilter(const StrokeCoupledRealization& r,
                                           const SisoStateSpace& filter);

// The monitored valve outputs of a stroke-coupled actuator.
enum ValveOutput : int {
  kFrontValveCommand = 0,  // commanded area before saturation, in^2
  kRearValveCommand,
  kFrontValveArea,  // effective (saturated, lagged) area, in^2
  kRearValveArea,
  kNumValveOutputs
};

// Actuator dynamics, the same for every channel (thesis 3.4a: TF is a scalar).
struct Actuator {
  // kPneumatic: one stroke-coupled actuator per truck (the lateral channels
  // f1, f2), present even with zero gains (its passive impedance).
  enum class Kind { kIdeal, kLag1, kLag2, kMeasured, kPneumatic };
  Kind kind = Kind::kIdeal;
  double bandwidth_hz = 5.0;     // lag1 break frequency 1/(2 pi tau); lag2 natural frequency. > 0
  double damping_ratio = 0.707;  // lag2 only, > 0
  // kMeasured: response/command tabulated against frequency (strictly
  // increasing, > 0 Hz), magnitude (-) and phase (rad); interpolated linearly
  // in log f; held at the end values outside the table.
  std::vector<double> table_hz, table_magnitude, table_phase_rad;
  // false: the printed eq 3.4.5 form (see the file comment). Diagnostic only.
  bool lag_acceleration_feedback = true;
  // true: Response(w) is the complex conjugate of the causal response (a
  // phase lead of the same magnitude, i.e. j w -> -j w in the lag). Not
  // causal: it has no state-space form, so rational() is false and the
  // frequency response takes the direct solve. Diagnostic only.
  bool conjugated = false;
  // kPneumatic only (its realization carries its own sensor chain:
  // WithCommandFilter).
  StrokeCoupledRealization pneumatic;
  // The sensor chain in front of every other kind (sensor_chain.h): no
  // states and unit gain by default.
  SisoStateSpace command_filter;
  bool stroke_coupled() const { return kind == Kind::kPneumatic; }

  bool IsValid(std::string* error) const;
  bool rational() const { return kind != Kind::kMeasured && !conjugated; }
  std::complex<double> Response(double omega_rad_s) const;
  // The causal response, whatever `conjugated` says.
  std::complex<double> CausalResponse(double omega_rad_s) const;
  // Transfer function of a rational actuator at a complex Laplace variable s
  // (Response(w) == Laplace(jw)); checked rational. For kPneumatic: f0 / f_i
  // with the stroke held.
  std::complex<double> Laplace(std::complex<double> s) const;
  // Reads a CSV with header `frequency_hz,magnitude,phase_deg`. Throws
  // UserError naming file, line and column.
  static Actuator FromCsv(const std::string& path);

  // SISO state-space of a rational actuator, its command filter first:
  // xi' = A xi + B fi, f0 = C xi + Dd fi.
  int num_states() const;
  void StateSpace(Eigen::MatrixXd* a, Eigen::VectorXd* b, Eigen::RowVectorXd* c, double* d) const;

 private:
  std::complex<double> OwnResponse(double omega_rad_s) const;
  int own_states() const;
  void OwnStateSpace(Eigen::MatrixXd* a, Eigen::VectorXd* b, Eigen::RowVectorXd* c,
                     double* d) const;
};

// actuator.dynamics: the names of Actuator::Kind in a study file.
inline constexpr EnumName<Actuator::Kind> kActuatorDynamicsNames[] = {
    {Actuator::Kind::kIdeal, "ideal"},
    {Actuator::Kind::kLag1, "lag1"},
    {Actuator::Kind::kLag2, "lag2"},
    {Actuator::Kind::kMeasured, "measured"},
    {Actuator::Kind::kPneumatic, "pneumatic"}};
constexpr std::span<const EnumName<Actuator::Kind>> EnumNames(Actuator::Kind) {
  return kActuatorDynamicsNames;
}

}  // namespace railopt::vehicle
