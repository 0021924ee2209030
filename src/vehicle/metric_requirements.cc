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

#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>

namespace railopt::vehicle {
namespace {

// The frequency-domain car's figures of its pneumatic actuator: the travel
// limit, the linearized loop, the valve, the air and the chambers.
constexpr std::string_view kLinearizedActuatorMetrics[] = {
    "travel_limit_crossing_rate_per_min",
    "actuator_stroke_damping_lb_s_ft",
    "actuator_loop_damping_ratio",
    "rms_valve_area_in2",
    "rms_front_valve_area_in2",
    "rms_rear_valve_area_in2",
    "valve_saturation_fraction",
    "valve_equivalent_gain",
    "equivalent_linearization_iterations",
    "avg_flow_lbm_s",
    "free_air_cfm",
    "compressor_power_hp",
    "power_isothermal_hp_per_car",
    "power_adiabatic_hp_per_car",
    "chamber_mean_pressure_psia",
    "rms_chamber_pressure_difference_psi",
    "actuator_gain_margin_db",
    "actuator_phase_margin_deg",
    "chamber_capacity_error_ratio",
    "linearization_validity",
    "min_chamber_pressure_margin_psi",
    "free_air_cfm_per_car",
    "free_air_supply_fraction",
};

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

template <size_t N>
bool IsListed(const std::string_view (&list)[N], std::string_view metric) {
  return std::find(std::begin(list), std::end(list), metric) != std::end(list);
}

// False, with what would compute the metric.
bool NotComputed(MetricRequirement* needed, std::string key, std::string setting) {
  if (needed != nullptr) *needed = {std::move(key), std::move(setting)};
  return false;
}

bool PneumaticActuator(const ParameterSet& parameters) {
  return parameters.Choice("actuator.dynamics") == "pneumatic";
}

bool NeedsPneumaticActuator(MetricRequirement* needed) {
  return NotComputed(needed, "actuator.dynamics", "actuator.dynamics = \"pneumatic\"");
}

// The critical speed is searched only when asked (it costs ~18 eigenvalue solves).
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
  const std::string& dynamics = parameters.Choice("actuator.dynamics");
  // An ideal actuator has no bandwidth to state; a measured response's table
  // is not searched for one.
  if (metric == "actuator_bandwidth_hz" && (dynamics == "ideal" || dynamics == "measured"))
    return NotComputed(needed, "actuator.dynamics",
                       "actuator.dynamics = \"lag1\", \"lag2\" or \"pneumatic\"");
  if (IsListed(kLinearizedActuatorMetrics, metric) && !PneumaticActuator(parameters))
    return NeedsPneumaticActuator(needed);
  return true;
}

bool ModesModel::ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                                MetricRequirement* needed) const {
  return CriticalSpeedComputed(parameters, metric, needed);
}

bool VehicleTimeModel::ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                                      MetricRequirement* needed) const {
  if (IsListed(kTimeActuatorMetrics, metric) && !PneumaticActuator(parameters))
    return NeedsPneumaticActuator(needed);
  // A bang-bang valve has no area command to saturate.
  if (metric == "valve_saturation_fraction" && parameters.Choice("valve.kind") != "spool")
    return NotComputed(needed, "valve.kind", "valve.kind = \"spool\"");
  // A standard error needs the spread of two realizations at least.
  if (metric.ends_with(".std_error") && parameters.Integer("track.realizations") < 2)
    return NotComputed(needed, "track.realizations", "track.realizations = 2 or more");
  return true;
}

}  // namespace railopt::vehicle
