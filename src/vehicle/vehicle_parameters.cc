// The parameter reading of the `vehicle` and `modes` models: a ParameterSet
// of VehicleSchema() into a VehicleDesign in internal units.
#include <string>

#include "vehicle_model_internal.h"
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/pneumatic/linear_actuator_keys.h>
#include <railopt/signal/profile.h>
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/design_limits.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace internal {
const std::string& RequiredPath(const ParameterSet& ps, const std::string& path_key,
                                const std::string& selector_key) {
  const std::string& path = ps.Path(path_key);
  if (path.empty())
    throw UserError(ps.Source(selector_key), selector_key,
                    "'" + ps.Choice(selector_key) + "' needs " + path_key + " (a CSV file)");
  return path;
}

// Fitted with an intercept, as the profile study fits it. It replaces
// vehicle.conicity (which the Table 3.4.1 include sets). Throws UserError
// naming the file (bad data, too few points) or the key (a conicity that is
// not positive).
double ProfileConicity(const ParameterSet& ps) {
  const std::string& path = ps.Path("wheelrail.profile_file");
  signal::TreadRange range;
  range.lower_in = -ps.Internal("wheelrail.amplitude");
  range.upper_in = ps.Internal("wheelrail.amplitude");
  const double conicity = signal::EffectiveConicity(signal::ReadProfileCsv(path), range).value;
  if (!(conicity > 0.0))
    throw UserError(
        ps.Source("wheelrail.profile_file"), "wheelrail.profile_file",
        "effective conicity " + std::to_string(conicity) + " of " + path + " is not positive");
  return conicity;
}

pneumatic::LinearActuatorOptions InstalledLinearActuator(const ParameterSet& ps) {
  pneumatic::LinearActuatorOptions options = pneumatic::ReadLinearActuator(ps);
  AddLineVolume(ps, &options.geometry);
  return options;
}

}  // namespace internal

namespace {

using internal::ActuatorDynamics;

// The Actuator kind of a choice: the pneumatic one is ideal until its
// linearized realization replaces it (PneumaticForm::kLinearized).
Actuator::Kind ActuatorKindOf(ActuatorDynamics dynamics) {
  switch (dynamics) {
    case ActuatorDynamics::kLag1:
      return Actuator::Kind::kLag1;
    case ActuatorDynamics::kLag2:
      return Actuator::Kind::kLag2;
    case ActuatorDynamics::kMeasured:
      return Actuator::Kind::kMeasured;
    case ActuatorDynamics::kIdeal:
    case ActuatorDynamics::kPneumatic:
      break;
  }
  return Actuator::Kind::kIdeal;
}

// actuator.*: a lag, a measured response, or the pneumatic actuator
// linearized about its operating point, with how its valve saturation is
// linearized (solver.equivalent_linearization*).
void ReadDesignActuator(const ParameterSet& ps, PneumaticForm form, VehicleDesign* design) {
  VehicleDesign& d = *design;
  const ActuatorDynamics dynamics = internal::ReadActuatorDynamics(ps);
  if (dynamics == ActuatorDynamics::kMeasured)
    d.actuator =
        Actuator::FromCsv(internal::RequiredPath(ps, "actuator.file", "actuator.dynamics"));
  d.actuator.kind = ActuatorKindOf(dynamics);
  if (dynamics == ActuatorDynamics::kPneumatic && form == PneumaticForm::kLinearized) {
    const pneumatic::LinearActuatorOptions options = internal::InstalledLinearActuator(ps);
    std::string why;
    if (!options.IsValid(&why))
      throw UserError(ps.Source("actuator.dynamics"), "actuator.dynamics", why);
    d.pneumatic.emplace(options);
    d.actuator = VehicleActuatorOf(*d.pneumatic, 1.0, d.CommandFilter());
    d.pneumatic_linearization.equivalent = ps.Flag("solver.equivalent_linearization");
    d.pneumatic_linearization.statistical_pressures = ps.Flag("solver.statistical_pressures");
    d.pneumatic_linearization.tolerance = ps.Real("solver.equivalent_linearization_tolerance");
    d.pneumatic_linearization.max_iterations =
        static_cast<int>(ps.Integer("solver.equivalent_linearization_max_iterations"));
  }
  d.actuator.bandwidth_hz = ps.Real("actuator.bandwidth_hz");
  d.actuator.damping_ratio = ps.Real("actuator.damping_ratio");
  d.actuator.lag_acceleration_feedback = ps.Flag("actuator.lag_acceleration_feedback");
}

}  // namespace

VehicleDesign DesignFromParameters(const ParameterSet& ps, PneumaticForm form) {
  VehicleDesign d;
  for (const internal::VehicleKey& k : internal::VehicleKeys())
    d.vehicle.*(k.field) = ps.Internal(k.key);
  if (!ps.Path("wheelrail.profile_file").empty())
    d.vehicle.conicity = internal::ProfileConicity(ps);
  d.speed_in_per_s = ps.Internal("operation.speed_mph");
  d.limits = ReadDesignLimits(ps);
  d.track_class = static_cast<int>(ps.Integer("track.class"));
  d.track_scale = ps.Real("track.scale");
  d.track_min_wavelength_in = ps.Internal("track.min_wavelength_ft");
  d.local_control = ps.Choice<internal::ControlLaw>("control.law") == internal::ControlLaw::kLocal;
  d.cv = ps.Internal("control.cv");
  d.sensor.filter_hz = ps.Real("sensor.filter_hz");
  d.sensor.filter_order = static_cast<int>(ps.Integer("sensor.filter_order"));
  d.sensor.sample_hz = ps.Real("control.sample_hz");
  d.sensor.delay_s = ps.Internal("control.delay_ms");
  d.accel_noise_in_s2 = ps.Real("sensor.accel_noise_g") * units::kStandardGravity;
  d.ca = ps.Internal("control.ca");
  if (ps.Choice<internal::TrackKind>("track.kind") == internal::TrackKind::kMeasured)
    d.measured_track.push_back(track::TabulatedSpatialPsd::FromCsv(
        internal::RequiredPath(ps, "track.file", "track.kind")));
  ReadDesignActuator(ps, form, &d);
  d.grid.f_min_hz = ps.Real("solver.f_min_hz");
  d.grid.f_max_hz = ps.Real("solver.f_max_hz");
  d.grid.points_per_decade = ps.Real("solver.points_per_decade");
  d.compute_critical_speed = ps.Flag("solver.compute_critical_speed");
  d.critical.v_max_mph = ps.Real("solver.critical_v_max_mph");
  d.critical.growth = ps.Real("solver.critical_growth");
  d.critical.tolerance_mph = ps.Real("solver.critical_tolerance_mph");
  d.model.roll_rate_creep_on_states = ps.Flag("model.roll_rate_creep_on_states");
  d.model.printed_truck_hts_sign = ps.Flag("model.printed_truck_hts_sign");
  d.actuator.conjugated = ps.Flag("model.conjugated_lag");
  if (!d.actuator.stroke_coupled()) d.actuator.command_filter = d.CommandFilter();
  return d;
}

}  // namespace railopt::vehicle
