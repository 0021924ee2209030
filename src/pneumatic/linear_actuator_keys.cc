#include "pneumatic/linear_actuator_keys.h"

#include "core/error.h"
#include "pneumatic/model_common.h"

namespace railopt::pneumatic {

void AddLinearActuatorSchema(ParameterSchema* s, double default_max_area) {
  internal::AddActuatorSchema(s);
  internal::AddValveSchema(s, default_max_area);
  internal::AddGasSchema(s);
  internal::AddSupplySchema(s);
}

LinearActuatorOptions ReadLinearActuator(const ParameterSet& p) {
  LinearActuatorOptions o;
  o.geometry = internal::ReadGeometry(p);
  o.polytropic_n = p.Real("actuator.polytropic_n");
  o.gas = internal::ReadGas(p);
  o.supply = internal::ReadSupply(p);
  o.valve = internal::ReadValve(p);
  o.feedback = internal::ReadFeedback(p);
  o.kf = p.Internal("actuator.kf");
  return o;
}

void ValidateLinearActuator(const ParameterSet& p) {
  auto check = [&p](bool ok, const std::string& key, const std::string& message) {
    if (!ok) throw UserError(p.Source(key), key, message);
  };
  check(p.Choice("valve.kind") == "spool", "valve.kind",
        "the linearized actuator needs a spool valve (a bang-bang valve has no small-signal "
        "form; use the airmass model)");
  check(p.Choice("failure") == "none", "failure",
        "failure states are not linear; use the airmass model");
  internal::ValidateSupplyAndChambers(p);
}

}  // namespace railopt::pneumatic
