// The study-file keys of the pneumatic actuator, linearized or nonlinear, for
// models outside src/pneumatic that carry it (the 15-DOF car in the frequency
// and time domains): the same keys, units and meaning as the airmass model's
// (actuator.*, valve.*, supply.*, gas.*, failure), read by the same code.
#pragma once

#include <railopt/model/model.h>
#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/pneumatic/truck_actuator.h>

namespace railopt::pneumatic {

// Adds the actuator, valve, supply and gas keys (valve.max_area defaulting to
// `default_max_area`, in^2).
void AddLinearActuatorSchema(ParameterSchema* schema, double default_max_area);
// Reads them in internal units.
LinearActuatorOptions ReadLinearActuator(const ParameterSet& parameters);
// Cross-key checks of a linearized actuator; throws UserError naming the key:
// a spool valve, no failure state, supply above exhaust, a cylinder's dead volume.
void ValidateLinearActuator(const ParameterSet& parameters);

// The nonlinear actuator of one truck (any valve, any failure state).
TruckActuatorOptions ReadTruckActuator(const ParameterSet& parameters);
// Its cross-key checks: supply above exhaust, a cylinder's dead volume, a
// valve bandwidth only on a spool valve; throws UserError naming the key.
void ValidateTruckActuator(const ParameterSet& parameters);

}  // namespace railopt::pneumatic
