// The cross-key checks of the `vehicle` and `modes` models' parameters
// (ValidateVehicleParameters): the measured files named and readable, the
// pneumatic actuator, the options that need a lag, the solver's ranges.
#include <string>

#include "vehicle_model_internal.h"
#include <railopt/core/error.h>
#include <railopt/pneumatic/linear_actuator_keys.h>
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {

void ValidateVehicleParameters(const ParameterSet& ps, PneumaticForm form) {
  using internal::ActuatorDynamics;
  const ActuatorDynamics dynamics = internal::ReadActuatorDynamics(ps);
  const bool is_pneumatic = dynamics == ActuatorDynamics::kPneumatic;
  // Measured inputs: the file must be named and must parse (UserError naming
  // the file, line and column otherwise).
  if (ps.Choice<internal::TrackKind>("track.kind") == internal::TrackKind::kMeasured)
    (void)track::TabulatedSpatialPsd::FromCsv(
        internal::RequiredPath(ps, "track.file", "track.kind"));
  if (dynamics == ActuatorDynamics::kMeasured)
    (void)Actuator::FromCsv(internal::RequiredPath(ps, "actuator.file", "actuator.dynamics"));
  if (!ps.Path("wheelrail.profile_file").empty()) (void)internal::ProfileConicity(ps);
  if (is_pneumatic && form == PneumaticForm::kNonlinear) pneumatic::ValidateTruckActuator(ps);
  if (is_pneumatic && form == PneumaticForm::kLinearized) {
    pneumatic::ValidateLinearActuator(ps);
    std::string why;
    if (!internal::InstalledLinearActuator(ps).IsValid(&why))
      throw UserError(ps.Source("actuator.dynamics"), "actuator.dynamics", why);
  }
  const bool lag = dynamics == ActuatorDynamics::kLag1 || dynamics == ActuatorDynamics::kLag2 ||
                   dynamics == ActuatorDynamics::kMeasured;
  if (ps.Flag("model.conjugated_lag") && !lag)
    throw UserError(ps.Source("model.conjugated_lag"), "model.conjugated_lag",
                    std::string("conjugates a lag: needs actuator.dynamics lag1, lag2 or "
                                "measured, not '") +
                        internal::ActuatorDynamicsName(dynamics) + "'");
  if (!(ps.Real("solver.f_max_hz") > ps.Real("solver.f_min_hz"))) {
    throw UserError(ps.Source("solver.f_max_hz"), "solver.f_max_hz",
                    "must be greater than solver.f_min_hz (" +
                        std::to_string(ps.Real("solver.f_min_hz")) + " Hz)");
  }
  if (!(ps.Real("solver.critical_v_max_mph") > 10.0)) {
    throw UserError(ps.Source("solver.critical_v_max_mph"), "solver.critical_v_max_mph",
                    "must exceed the 10 mph start of the search");
  }
}

}  // namespace railopt::vehicle
