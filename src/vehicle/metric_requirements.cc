// Which declared metrics a configuration of the car computes
// (Model::ComputesMetric). A metric it does not compute is absent from its
// evaluations (Metrics::AddAbsent), not 0: 0 mph of critical speed would read
// as unstable at every speed, and 0 hp of compressor power as an air supply
// that costs nothing. The evaluations leave the same metrics absent
// (vehicle_model.cc, design_limits.cc, vehicle_time_model.cc); the tests hold
// the two to each other (tests/vehicle/absent_metrics_test.cc).
#include <algorithm>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <railopt/pneumatic/valve.h>
#include <railopt/vehicle/modes_model.h>
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>

namespace railopt::vehicle {
namespace {

// The frequency-domain car's figures of its pneumatic actuator: the travel
// limit's crossings, and those that follow actuator_bandwidth_hz in the
// declared list (the linearized loop, the valve, the air and the chambers),
// which vehicle_model.cc reports absent in that order for another actuator.
bool LinearizedActuatorMetric(const Model& model, std::string_view metric) {
  if (metric == "travel_limit_crossing_rate_per_min") return true;
  const std::vector<std::string> names = model.metric_names();
  const auto bandwidth = std::find(names.begin(), names.end(), "actuator_bandwidth_hz");
  return bandwidth != names.end() && std::find(bandwidth + 1, names.end(), metric) != names.end();
}

// The time-domain car's valve and air figures (with their standard errors).
constexpr std::string_view kTimeActuatorMetrics[] = {
    "rms_front_valve_area_in2",
    "rms_rear_valve_area_in2",
    "avg_flow_lbm_s",
    "rms_front_valve_area_in2.std_error",
    "rms_rear_valve_area_in2.std_error",
    "avg_flow_lbm_s.std_error",
    "compressor_power_hp",
    "power_isothermal_hp_per_car",
    "peak_flow_lbm_s",
    "valve_saturation_fraction",
};

bool IsTimeActuatorMetric(std::string_view metric) {
  return std::find(std::begin(kTimeActuatorMetrics), std::end(kTimeActuatorMetrics), metric) !=
         std::end(kTimeActuatorMetrics);
}

// False, with what would compute the metric.
bool NotComputed(MetricRequirement* needed, std::string key, std::string setting) {
  if (needed != nullptr) *needed = {std::move(key), std::move(setting)};
  return false;
}

bool PneumaticActuator(const ParameterSet& parameters) {
  return parameters.Choice<Actuator::Kind>("actuator.dynamics") == Actuator::Kind::kPneumatic;
}

bool NeedsPneumaticActuator(MetricRequirement* needed) {
  return NotComputed(needed, "actuator.dynamics", "actuator.dynamics = \"pneumatic\"");
}

// The critical speed is searched only when asked (it costs ~0.3-0.5 ms).
bool CriticalSpeedComputed(const ParameterSet& parameters, std::string_view metric,
                           MetricRequirement* needed) {
  if (metric != "critical_speed_mph" || parameters.Flag("solver.compute_critical_speed"))
    return true;
  return NotComputed(needed, "solver.compute_critical_speed",
                     "solver.compute_critical_speed = true");
}

}  // namespace

bool VehicleModel::ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                                  MetricRequirement* needed) const {
  if (!CriticalSpeedComputed(parameters, metric, needed)) return false;
  const Actuator::Kind dynamics = parameters.Choice<Actuator::Kind>("actuator.dynamics");
  // An ideal actuator has no bandwidth to state; a measured response's table
  // is not searched for one.
  if (metric == "actuator_bandwidth_hz" &&
      (dynamics == Actuator::Kind::kIdeal || dynamics == Actuator::Kind::kMeasured))
    return NotComputed(needed, "actuator.dynamics",
                       "actuator.dynamics = \"lag1\", \"lag2\" or \"pneumatic\"");
  if (LinearizedActuatorMetric(*this, metric) && !PneumaticActuator(parameters))
    return NeedsPneumaticActuator(needed);
  return true;
}

bool ModesModel::ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                                MetricRequirement* needed) const {
  return CriticalSpeedComputed(parameters, metric, needed);
}

bool VehicleTimeModel::ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                                      MetricRequirement* needed) const {
  if (IsTimeActuatorMetric(metric) && !PneumaticActuator(parameters))
    return NeedsPneumaticActuator(needed);
  // A bang-bang valve has no area command to saturate.
  if (metric == "valve_saturation_fraction" &&
      parameters.Choice<pneumatic::ValveKind>("valve.kind") != pneumatic::ValveKind::kSpool)
    return NotComputed(needed, "valve.kind", "valve.kind = \"spool\"");
  // A standard error needs the spread of two realizations at least.
  if (metric.ends_with(".std_error") && parameters.Integer("track.realizations") < 2)
    return NotComputed(needed, "track.realizations", "track.realizations = 2 or more");
  return true;
}

}  // namespace railopt::vehicle
