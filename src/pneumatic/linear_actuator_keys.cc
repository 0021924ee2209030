#include <railopt/pneumatic/linear_actuator_keys.h>

#include "linear_single_mass.h"
#include "model_common.h"
#include <railopt/core/error.h>

namespace railopt::pneumatic {

void AddLinearActuatorSchema(ParameterSchema* s, double default_max_area) {
  internal::AddActuatorSchema(s);
  internal::AddValveSchema(s, default_max_area);
  internal::AddGasSchema(s);
  internal::AddSupplySchema(s);
}

LinearActuatorOptions ReadLinearActuator(const ParameterSet& p) {
  // The nonlinear models' reading of the keys, cut to the linear actuator's
  // fields: one mapping from keys to fields serves both.
  SingleMassOptions o;
  internal::ReadActuatorCommon(p, &o);
  return LinearActuatorOptionsOf(o);
}

void ValidateLinearActuator(const ParameterSet& p) {
  auto check = [&p](bool ok, const std::string& key, const std::string& message) {
    if (!ok) throw UserError(p.Source(key), key, message);
  };
  check(p.Choice<ValveKind>("valve.kind") == ValveKind::kSpool, "valve.kind",
        "the linearized actuator needs a spool valve (a bang-bang valve has no small-signal "
        "form; use the airmass model)");
  check(internal::ReadFailure(p) == Failure::kNone, "failure",
        "failure states are not linear; use the airmass model");
  internal::ValidateSupplyAndChambers(p);
}

TruckActuatorOptions ReadTruckActuator(const ParameterSet& p) {
  TruckActuatorOptions o;
  internal::ReadActuatorCommon(p, &o);
  return o;
}

void ValidateTruckActuator(const ParameterSet& p) {
  internal::ValidateSupplyAndChambers(p);
  if (p.Internal("valve.bandwidth_hz") > 0.0 &&
      p.Choice<ValveKind>("valve.kind") != ValveKind::kSpool)
    throw UserError(p.Source("valve.bandwidth_hz"), "valve.bandwidth_hz",
                    "applies only to valve.kind = \"spool\" (a bang-bang valve's speed is "
                    "valve.switch_time); set it to 0");
  std::string why;
  if (!ReadTruckActuator(p).IsValid(&why))
    throw UserError(p.Source("actuator.dynamics"), "actuator.dynamics", why);
}

}  // namespace railopt::pneumatic
