// The 15-DOF car with one linearized pneumatic actuator per truck (sections
// 4.3-4.5 joined to chapter 3): the actuator's command-to-force response and
// its passive stroke impedance both enter the car (Actuator::Kind::kPneumatic).
// The linearization is statistical: each truck's valve saturation is replaced
// by its equivalent gain and its orifice flows by their averages over the
// chambers' Gaussian pressures (mean pressure, flow gain, leak), iterated
// until they agree with the statistics of the car they produce.
// docs/full-car-pneumatic.md gives the method and where it stops being valid.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "../../../src/vehicle/response_sweep.h"
#include <railopt/model/model.h>
#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/vehicle/active_control.h>

namespace railopt::vehicle {

struct VehicleDesign;
struct VehicleSpectra;

// How the actuators are linearized.
struct PneumaticLinearization {
  // true: the valve saturation by its equivalent (statistical) gain; false:
  // small signal (gain 1).
  bool equivalent = true;
  // true: the orifice flows, the mean pressure and the stiffness averaged over
  // the chambers' Gaussian pressures (flow_statistics.h); false: at the
  // small-signal operating point.
  bool statistical_pressures = true;
  double tolerance = 1e-4;  // on the gains, relative, (0, 0.1]
  int max_iterations = 40;  // >= 1
  bool IsValid(std::string* error) const;
};

// The vehicle-convention actuator (active_control.h) of a linearized
// pneumatic actuator at `gains`: the carbody feels -F and the command is
// -F_des in the pneumatic convention. `filter`: the sensor chain in front of
// its command (RealizeSensorChain; none by default).
Actuator VehicleActuatorOf(const pneumatic::LinearActuator& actuator,
                           const pneumatic::ActuatorGains& gains,
                           const SisoStateSpace& filter = {});
Actuator VehicleActuatorOf(const pneumatic::LinearActuator& actuator, double valve_gain,
                           const SisoStateSpace& filter = {});

// What one truck's actuator was linearized about, and its statistics there.
struct TruckLinearization {
  pneumatic::ActuatorGains gains;            // N, K_q, K_p, P_m
  double rms_command_in2 = 0.0;              // the valve's area command
  double rms_pressure_difference_psi = 0.0;  // p_d = P_a - P_b
  double area_pressure_correlation = 0.0;    // of the valve area and p_d
  pneumatic::ValveStatistics valve;
  // The force loop's margins, broken at the valve with the car attached
  // (ValveLoopGains; kNoCrossingDb and 180 deg when it never crosses).
  double gain_margin_db = kNoCrossingDb;
  double phase_margin_deg = 180.0;
};

struct PneumaticCarSolution {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;
  std::array<TruckLinearization, 2> truck;  // front, rear
  int iterations = 0;                       // linearizations evaluated
  // The vehicle actuator at the trucks' mean gains: what the critical speed,
  // the modes and the actuator's own figures (bandwidth, damping) use.
  Actuator actuator;
  pneumatic::ActuatorGains mean_gains;
  // The smaller valve gain (the more saturated truck's).
  double valve_gain() const {
    return std::min(truck[0].gains.valve_gain, truck[1].gains.valve_gain);
  }
};

// Solves the car with the pneumatic actuator of `design` (its actuator field
// is replaced): fills `spectra` (and `abscissa`, the small-signal loop's) at
// the converged linearization, each truck at its own gains.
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

// Where the statistical linearization holds (docs/full-car-pneumatic.md,
// "Where it stops being valid", measured in results/linearization-gap.md).
// The chamber capacity's error ratio of one truck: the rms force its Gaussian
// pressure difference asks beyond the reach of the chambers (between exhaust
// and supply about the mean pressure), over the rms force error the
// linearized force loop carries. A fast loop (small error) whose chambers
// reach a bound tracks until they do and then falls behind in bursts that no
// Gaussian describes.
double CapacityErrorRatio(const pneumatic::LinearActuator& actuator, const TruckLinearization& t);
// The thresholds, from results/linearization-gap.md: every case that agreed
// with the nonlinear car within 3 % (motions, forces) and 5 % (flow) had a
// saturation share of at most 0.004 and a capacity error ratio of at most
// 1.36; the cases that disagreed had a share of 0.011 (a cylinder at full
// track level, 3.1 % off) or more, or (the thesis design, share 0.076) a
// ratio of 15. The untested range between is counted outside.
inline constexpr double kValidSaturationFraction = 0.01;
inline constexpr double kValidCapacityErrorRatio = 1.5;
// max(saturation / its threshold, capacity error ratio / its threshold): at
// most 1 where the linearization holds.
double LinearizationValidity(double saturation_fraction, double capacity_error_ratio);

}  // namespace railopt::vehicle
