// Parameter schema pieces shared by the pneumatic models (internal to
// src/pneumatic): the keys of gas, supply, actuator, valve, force loop and
// integration, and their conversion from the key's unit to the internal system.
#pragma once

#include <span>
#include <string>

#include <railopt/core/enum_names.h>
#include <railopt/model/model.h>
#include <railopt/pneumatic/single_mass.h>
#include <railopt/pneumatic/valve_actuator.h>

// The study-file names of the choice keys' enums (core/enum_names.h), in the
// order `railopt keys` lists them.
namespace railopt::pneumatic {

inline constexpr EnumName<ActuatorKind> kActuatorKindNames[] = {
    {ActuatorKind::kAirspring, "airspring"}, {ActuatorKind::kCylinder, "cylinder"}};
constexpr std::span<const EnumName<ActuatorKind>> EnumNames(ActuatorKind) {
  return kActuatorKindNames;
}

inline constexpr EnumName<ForceFeedback> kForceFeedbackNames[] = {
    {ForceFeedback::kLoadCell, "load-cell"}, {ForceFeedback::kPressure, "pressure"}};
constexpr std::span<const EnumName<ForceFeedback>> EnumNames(ForceFeedback) {
  return kForceFeedbackNames;
}

inline constexpr EnumName<FlowModel> kFlowModelNames[] = {{FlowModel::kThesis, "thesis"},
                                                          {FlowModel::kIso6358, "iso6358"}};
constexpr std::span<const EnumName<FlowModel>> EnumNames(FlowModel) { return kFlowModelNames; }

inline constexpr EnumName<Failure> kFailureNames[] = {
    {Failure::kNone, "none"},     {Failure::kClosed, "closed"},
    {Failure::kSupply, "supply"}, {Failure::kAtmosphere, "atmosphere"},
    {Failure::kSplit, "split"},   {Failure::kZeroCommand, "zero-command"}};
constexpr std::span<const EnumName<Failure>> EnumNames(Failure) { return kFailureNames; }

inline constexpr EnumName<IntegratorKind> kIntegratorKindNames[] = {
    {IntegratorKind::kAdaptive, "adaptive"},
    {IntegratorKind::kDysysRk4, "dysys-rk4"},
    {IntegratorKind::kRk4, "rk4"}};
constexpr std::span<const EnumName<IntegratorKind>> EnumNames(IntegratorKind) {
  return kIntegratorKindNames;
}

}  // namespace railopt::pneumatic

namespace railopt::pneumatic::internal {

// valve.switch_mode: a bang-bang valve clocked at multiples of its switch time,
// or free to change after a minimum dwell (ValveOptions::clocked).
enum class ValveSwitchMode { kClocked, kDwell };
inline constexpr EnumName<ValveSwitchMode> kValveSwitchModeNames[] = {
    {ValveSwitchMode::kClocked, "clocked"}, {ValveSwitchMode::kDwell, "dwell"}};
constexpr std::span<const EnumName<ValveSwitchMode>> EnumNames(ValveSwitchMode) {
  return kValveSwitchModeNames;
}

// The airmass model's actuator.mode: SingleMassOptions::mode, and the linearized
// pneumatic actuator (which reads as kPneumatic otherwise).
enum class AirmassMode { kPassive, kIdeal, kPneumatic, kPneumaticLinear };
inline constexpr EnumName<AirmassMode> kAirmassModeNames[] = {
    {AirmassMode::kPassive, "passive"},
    {AirmassMode::kIdeal, "ideal"},
    {AirmassMode::kPneumatic, "pneumatic"},
    {AirmassMode::kPneumaticLinear, "pneumatic-linear"}};
constexpr std::span<const EnumName<AirmassMode>> EnumNames(AirmassMode) {
  return kAirmassModeNames;
}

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
