// The study-file keys of the linearized pneumatic actuator, for models outside
// src/pneumatic that carry it (the 15-DOF car): the same keys, units and
// meaning as the airmass model's (actuator.*, valve.*, supply.*, gas.*,
// failure), read by the same code.
#pragma once

#include "model/model.h"
#include "pneumatic/linear_actuator.h"

namespace railopt::pneumatic {

// Adds the actuator, valve, supply and gas keys (valve.max_area defaulting to
// `default_max_area`, in^2).
void AddLinearActuatorSchema(ParameterSchema* schema, double default_max_area);
// Reads them in internal units.
LinearActuatorOptions ReadLinearActuator(const ParameterSet& parameters);
// Cross-key checks of a linearized actuator; throws UserError naming the key:
// a spool valve, no failure state, supply above exhaust, a cylinder's dead volume.
void ValidateLinearActuator(const ParameterSet& parameters);

}  // namespace railopt::pneumatic
