// Parameter schema pieces shared by the pneumatic models (internal to
// src/pneumatic): the keys of gas, supply, actuator, valve, force loop and
// integration, and their conversion from the key's unit to the internal system.
#pragma once

#include <string>

#include <railopt/model/model.h>
#include <railopt/pneumatic/single_mass.h>
#include <railopt/pneumatic/valve_actuator.h>

namespace railopt::pneumatic::internal {

void AddGasSchema(ParameterSchema* schema);
void AddSupplySchema(ParameterSchema* schema);
void AddActuatorSchema(ParameterSchema* schema);
void AddValveSchema(ParameterSchema* schema, double default_max_area);
void AddSimSchema(ParameterSchema* schema, double duration, double dt);

GasProperties ReadGas(const ParameterSet& p);
SupplyConditions ReadSupply(const ParameterSet& p);
ActuatorGeometry ReadGeometry(const ParameterSet& p);
ValveOptions ReadValve(const ParameterSet& p);
Failure ReadFailure(const ParameterSet& p);
ForceFeedback ReadFeedback(const ParameterSet& p);
IntegratorKind ReadIntegrator(const ParameterSet& p);
ode::AdaptiveOptions ReadAdaptive(const ParameterSet& p);

// Cross-key checks common to the models; throws UserError naming a key.
void ValidateCommon(const ParameterSet& p);
// The part of them without sim.* keys: supply above exhaust, chamber volumes.
void ValidateSupplyAndChambers(const ParameterSet& p);

// Table of a trace.
Table MakeTable(const std::string& name, const Trace& trace);

// The integrator's statistics as metrics.
void AddIntegratorMetrics(const ode::IntegrationSummary& summary, Metrics* metrics);

// The failed evaluation of a simulation that stopped (result.ok false): an
// infeasible design, a non-finite state, else the integrator's failure. Result:
// SingleMassResult or ValveActuatorResult.
template <class Result>
Evaluation FailureOf(const Result& r) {
  EvaluationStatus status = EvaluationStatus::kIntegratorFailure;
  if (r.infeasible) status = EvaluationStatus::kInfeasibleDesign;
  if (r.integration.termination == ode::Termination::kNonFinite)
    status = EvaluationStatus::kNonFinite;
  return Evaluation::Failure(status, r.reason);
}

// The actuator, valve and gas keys shared by every pneumatic model, into any
// options struct with those fields (SingleMassOptions, ValveActuatorOptions).
template <class ActuatorOptions>
void ReadActuatorCommon(const ParameterSet& p, ActuatorOptions* o) {
  o->geometry = ReadGeometry(p);
  o->polytropic_n = p.Real("actuator.polytropic_n");
  o->initial_pressure = p.Internal("actuator.initial_pressure");
  o->gas = ReadGas(p);
  o->supply = ReadSupply(p);
  o->valve = ReadValve(p);
  o->feedback = ReadFeedback(p);
  o->failure = ReadFailure(p);
  o->kf = p.Internal("actuator.kf");
}

}  // namespace railopt::pneumatic::internal
