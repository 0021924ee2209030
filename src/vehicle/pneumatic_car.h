// The 15-DOF car with one linearized pneumatic actuator per truck (sections
// 4.3-4.5 joined to chapter 3): the actuator's command-to-force response and
// its passive stroke impedance both enter the car (Actuator::Kind::kPneumatic),
// and the valve's area saturation is replaced by its equivalent (statistical)
// gain, iterated until it agrees with the rms valve command it produces.
// docs/full-car-pneumatic.md gives the method and where it stops being valid.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/vehicle/active_control.h>

namespace railopt::vehicle {

struct VehicleDesign;
struct VehicleSpectra;

// How the valve saturation is linearized.
struct PneumaticLinearization {
  // true: equivalent (statistical) linearization; false: small signal (gain 1).
  bool equivalent = true;
  double tolerance = 1e-4;  // on the equivalent gain, (0, 0.1]
  int max_iterations = 40;  // >= 1
  bool IsValid(std::string* error) const;
};

// The vehicle-convention actuator (active_control.h) of a linearized
// pneumatic actuator with valve equivalent gain `valve_gain` in (0, 1]: the
// carbody feels -F and the command is -F_des in the pneumatic convention.
Actuator VehicleActuatorOf(const pneumatic::LinearActuator& actuator, double valve_gain);

struct PneumaticCarSolution {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;
  double valve_gain = 1.0;  // equivalent gain N of the converged loop
  int iterations = 0;       // frequency responses computed
  Actuator actuator;        // the vehicle actuator at valve_gain
  // Per truck (front, rear): statistics of its valve.
  std::array<pneumatic::ValveStatistics, 2> valve;
  std::array<double, 2> rms_command_in2{};
};

// Solves the car with the pneumatic actuator of `design` (its actuator field
// is replaced): fills `spectra` (and `abscissa`) at the converged gain. The
// gain is the one of the more saturated truck (the larger rms command), so
// both trucks share one realization; each truck's statistics use its own rms.
PneumaticCarSolution SolvePneumaticCar(const VehicleDesign& design,
                                       const pneumatic::LinearActuator& actuator,
                                       const PneumaticLinearization& options,
                                       const std::vector<double>& f_hz, VehicleSpectra* spectra,
                                       double* abscissa);

// The pneumatic actuator figures of a solved car (metric names in
// docs/full-car-pneumatic.md): bandwidth and stroke damping of the actuator
// at the converged gain, valve statistics, mean supply flow per truck, its
// free-air volume and the compressor power per car (eqs 4.4.16-4.4.18).
void AddPneumaticMetrics(const pneumatic::LinearActuator& actuator,
                         const PneumaticCarSolution& solution, Metrics* metrics);

}  // namespace railopt::vehicle
