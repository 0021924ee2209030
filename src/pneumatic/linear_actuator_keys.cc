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
  check(p.Real("supply.pressure") > p.Real("supply.exhaust_pressure"), "supply.pressure",
        "must exceed supply.exhaust_pressure");
  if (p.Choice("actuator.kind") == "cylinder") {
    check(p.Real("actuator.dead_volume") > 0.0, "actuator.dead_volume",
          "a cylinder needs a dead volume > 0");
  } else {
    check(p.Internal("actuator.nominal_volume") + p.Internal("actuator.dead_volume") > 0.0,
          "actuator.nominal_volume", "chamber volume must be > 0");
  }
}

}  // namespace railopt::pneumatic
