#include "model_common.h"

#include <numbers>
#include <string>

#include <railopt/core/error.h>

namespace railopt::pneumatic::internal {

using Spec = ParameterSpec;

// The real-axis stability limit of classic RK4: |1 + z + z^2/2 + z^3/6 + z^4/24| = 1
// at z = -2.7853 (a fixed step is stable on dy/dt = -w y for w dt <= 2.7853).
constexpr double kRk4StabilityLimit = 2.785;

void AddGasSchema(ParameterSchema* s) {
  s->Add(Spec::Real("gas.k", "", 1.4, "k", "ratio of specific heats (Table 4.5.1)")
             .Range(1.0 + 1e-9, 2.0));
  s->Add(Spec::Real("gas.R", "in^2/s^2/degR", 2.47e5, "R",
                    "gas constant of air; 2.47e5 as in section 4.4b (Table 4.5.1 prints 2.4e5, "
                    "which gives 3 % more flow; docs/pneumatic.md)")
             .Positive());
  s->Add(Spec::Real("gas.g", "in/s^2", 386.0, "g",
                    "gravity: weight flow W = g x mass flow; accelerations in g (Table 4.5.1)")
             .Positive());
}

void AddSupplySchema(ParameterSchema* s) {
  s->Add(
      Spec::Real("supply.pressure", "psia", 144.7, "P_s", "supply pressure, 130 psig (Table 4.5.1)")
          .Positive());
  s->Add(Spec::Real("supply.exhaust_pressure", "psia", 14.7, "P_e",
                    "exhaust (atmospheric) pressure (Table 4.5.1)")
             .Positive());
  s->Add(Spec::Real("supply.temperature", "degR", 530.0, "T_s",
                    "stagnation temperature of all flows and chambers (Table 4.5.1)")
             .Positive());
}

void AddActuatorSchema(ParameterSchema* s) {
  s->Add(Spec::Choice("actuator.kind", ActuatorKind::kAirspring,
                      "airspring pair (eqs 4.5.6-4.5.7) or constant-bore cylinder (section 5.5)"));
  s->Add(Spec::Real("actuator.kf", "in^2/lbf", 0.0003, "k_f",
                    "force-loop gain: valve area = k_f (F_des - F_meas) (section 4.5b)")
             .NonNegative());
  s->Add(Spec::Real("actuator.nominal_volume", "in^3", 150.0, "V_o",
                    "airspring chamber volume at zero stroke (Table 4.5.1, eq 4.5.7)")
             .Positive());
  s->Add(Spec::Real("actuator.avo", "in^2", 27.3, "A_vo",
                    "airspring volume change per stroke dV/dy (Table 4.5.1, eq 4.5.7)"));
  s->Add(Spec::Real("actuator.apo", "in^2", 25.7, "A_po",
                    "airspring effective area at zero stroke (Table 4.5.1, eq 4.5.6)"));
  s->Add(Spec::Real("actuator.cap", "in", -3.9, "C_ap",
                    "airspring area change per stroke dA/dy, in^2/in (Table 4.5.1, eq 4.5.6)"));
  s->Add(
      Spec::Real("actuator.dead_volume", "in^3", 0.0, "V_d",
                 "extra volume per chamber (lines, fittings); a cylinder needs > 0 (section 5.5)")
          .NonNegative());
  s->Add(
      Spec::Real("actuator.cylinder_area", "in^2", 25.0, "A_p", "cylinder bore area (section 5.5)")
          .Positive());
  s->Add(Spec::Real("actuator.travel_in", "in", 1.5, "",
                    "cylinder travel from centre to its end stop (half stroke; apart from "
                    "bumpstop.clearance): V = V_d + A_p (travel +- y)")
             .Positive());
  s->Add(Spec::Real("actuator.polytropic_n", "", 1.4, "n",
                    "polytropic exponent of eq 4.4.8: 1 isothermal, 1.4 adiabatic (eq 4.4.9)")
             .Range(1.0, 1.4));
  s->Add(Spec::Real("actuator.initial_pressure", "psia", 117.2, "P_ai,bi",
                    "initial pressure of both chambers (Table 4.5.1; eq 4.5.4)")
             .Positive());
  s->Add(Spec::Choice("actuator.force_feedback", ForceFeedback::kLoadCell,
                      "measured force: load cell, or (P_a - P_b) A_po (section 5.4)"));
}

void AddValveSchema(ParameterSchema* s, double default_max_area) {
  s->Add(Spec::Choice("valve.kind", ValveKind::kSpool,
                      "linear spool valve (4.5b) or solenoid bang-bang valve (5.3)"));
  s->Add(Spec::Real("valve.max_area", "in^2", default_max_area, "A_max",
                    "saturation / full-open effective area c_d A (Figure 5.2.1)")
             .Positive());
  s->Add(Spec::Real("valve.switch_time", "s", 0.0, "",
                    "bang-bang: state may change once per switch time; 0 = every step (5.3)")
             .NonNegative());
  s->Add(Spec::Choice("valve.switch_mode", ValveSwitchMode::kClocked,
                      "bang-bang: changes only at multiples of the switch time, or after a "
                      "minimum dwell since the last change (docs/pneumatic.md)"));
  s->Add(Spec::Real("valve.dead_zone", "lbf", 0.0, "",
                    "bang-bang: force error below which the valve closes (Figure 5.3.2)")
             .NonNegative());
  s->Add(Spec::Real("valve.bandwidth_hz", "Hz", 0.0, "f_v",
                    "spool valve's first-order response corner frequency; 0 = instantaneous "
                    "(infinite bandwidth)")
             .NonNegative());
  s->Add(Spec::Choice("valve.flow_model", FlowModel::kThesis,
                      "orifice flow: eqs 4.4.10-4.4.12, or ISO 6358 with C matched to the area"));
  s->Add(
      Spec::Real("valve.iso_critical_ratio", "", 0.528, "b", "ISO 6358 critical pressure ratio b")
          .Range(0.0, 0.999));
  s->Add(Spec::Choice("failure", Failure::kNone, "failure state of section 5.6"));
}

void AddSimSchema(ParameterSchema* s, double duration, double dt) {
  s->Add(Spec::Real("sim.duration", "s", duration, "FTIME", "simulated time").Positive());
  s->Add(Spec::Real("sim.dt", "s", dt, "DT",
                    "RK4 step, or the sample interval of the adaptive integrator")
             .Positive());
  s->Add(Spec::Choice("sim.integrator", IntegratorKind::kAdaptive,
                      "Dormand-Prince 5(4); DYSYS' sampled RK4; continuous fixed-step RK4"));
  s->Add(Spec::Real("sim.rtol", "", 1.0e-6, "", "adaptive: relative tolerance").Range(1e-14, 0.1));
  s->Add(Spec::Real("sim.atol", "", 1.0e-8, "", "adaptive: absolute tolerance (state units)")
             .Positive());
  s->Add(Spec::Integer("sim.max_steps", 2000000, "", "adaptive: step attempts before failing")
             .Range(1, 1e12));
  s->Add(Spec::Flag("sim.fortran_pi", true, "angular frequencies 2*3.14*f as in the FORTRAN"));
}

GasProperties ReadGas(const ParameterSet& p) {
  GasProperties gas;
  gas.k = p.Real("gas.k");
  gas.R = p.Internal("gas.R");
  gas.g = p.Internal("gas.g");
  return gas;
}

SupplyConditions ReadSupply(const ParameterSet& p) {
  SupplyConditions s;
  s.supply_pressure = p.Internal("supply.pressure");
  s.exhaust_pressure = p.Internal("supply.exhaust_pressure");
  s.temperature = p.Internal("supply.temperature");
  return s;
}

ActuatorGeometry ReadGeometry(const ParameterSet& p) {
  ActuatorGeometry g;
  g.kind = p.Choice<ActuatorKind>("actuator.kind");
  g.nominal_volume = p.Internal("actuator.nominal_volume");
  g.volume_gain = p.Internal("actuator.avo");
  g.nominal_area = p.Internal("actuator.apo");
  g.area_gain = p.Internal("actuator.cap");
  g.dead_volume = p.Internal("actuator.dead_volume");
  g.cylinder_area = p.Internal("actuator.cylinder_area");
  g.cylinder_half_stroke = p.Internal("actuator.travel_in");
  return g;
}

ValveOptions ReadValve(const ParameterSet& p) {
  ValveOptions v;
  v.kind = p.Choice<ValveKind>("valve.kind");
  v.max_area = p.Internal("valve.max_area");
  v.switch_time = p.Internal("valve.switch_time");
  v.clocked = p.Choice<ValveSwitchMode>("valve.switch_mode") == ValveSwitchMode::kClocked;
  v.dead_zone = p.Internal("valve.dead_zone");
  v.flow_model = p.Choice<FlowModel>("valve.flow_model");
  v.iso_critical_ratio = p.Real("valve.iso_critical_ratio");
  v.bandwidth_hz = p.Internal("valve.bandwidth_hz");
  return v;
}

Failure ReadFailure(const ParameterSet& p) { return p.Choice<Failure>("failure"); }

ForceFeedback ReadFeedback(const ParameterSet& p) {
  return p.Choice<ForceFeedback>("actuator.force_feedback");
}

IntegratorKind ReadIntegrator(const ParameterSet& p) {
  return p.Choice<IntegratorKind>("sim.integrator");
}

ode::AdaptiveOptions ReadAdaptive(const ParameterSet& p) {
  ode::AdaptiveOptions a;
  a.rtol = p.Real("sim.rtol");
  a.atol = p.Real("sim.atol");
  a.max_steps = static_cast<long>(p.Integer("sim.max_steps"));
  a.initial_dt = std::min(a.initial_dt, p.Internal("sim.dt"));
  a.min_dt = std::min(a.min_dt, a.initial_dt);
  return a;
}

void ValidateSupplyAndChambers(const ParameterSet& p) {
  auto check = [&p](bool ok, const std::string& key, const std::string& message) {
    if (!ok) throw UserError(p.Source(key), key, message);
  };
  check(p.Real("supply.pressure") > p.Real("supply.exhaust_pressure"), "supply.pressure",
        "must exceed supply.exhaust_pressure");
  if (p.Choice<ActuatorKind>("actuator.kind") == ActuatorKind::kCylinder) {
    check(p.Real("actuator.dead_volume") > 0.0, "actuator.dead_volume",
          "a cylinder needs a dead volume > 0");
  } else {
    check(p.Internal("actuator.nominal_volume") + p.Internal("actuator.dead_volume") > 0.0,
          "actuator.nominal_volume", "chamber volume must be > 0");
  }
}

void ValidateCommon(const ParameterSet& p) {
  auto check = [&p](bool ok, const std::string& key, const std::string& message) {
    if (!ok) throw UserError(p.Source(key), key, message);
  };
  ValidateSupplyAndChambers(p);
  check(p.Internal("sim.dt") <= p.Internal("sim.duration"), "sim.dt",
        "must not exceed sim.duration");
  // The spool's first-order response (docs/pneumatic.md, "Valve bandwidth").
  const double bandwidth = p.Internal("valve.bandwidth_hz");
  if (bandwidth > 0.0) {
    check(p.Choice<ValveKind>("valve.kind") == ValveKind::kSpool, "valve.bandwidth_hz",
          "applies only to valve.kind = \"spool\" (a bang-bang valve's speed is "
          "valve.switch_time); set it to 0");
    // A fixed-step RK4 integrates the spool's ds/dt = -2 pi f_v s + ... stably only
    // for 2 pi f_v dt <= 2.785 (RK4's real-axis stability limit); beyond it the
    // spool area diverges. The adaptive integrator chooses its own step.
    const bool lag_simulated = p.schema().Find("actuator.mode") == nullptr ||
                               p.Choice<AirmassMode>("actuator.mode") == AirmassMode::kPneumatic;
    if (lag_simulated && ReadIntegrator(p) != IntegratorKind::kAdaptive) {
      const double omega_dt = 2.0 * std::numbers::pi * bandwidth * p.Internal("sim.dt");
      check(omega_dt <= kRk4StabilityLimit, "valve.bandwidth_hz",
            "2 pi f_v sim.dt = " + std::to_string(omega_dt) +
                " exceeds 2.785, the fixed-step RK4's stability limit for the spool's "
                "first-order response: use sim.dt <= " +
                std::to_string(kRk4StabilityLimit / (2.0 * std::numbers::pi * bandwidth)) +
                " s or sim.integrator = \"adaptive\"");
    }
  }
}

Table MakeTable(const std::string& name, const Trace& trace) {
  Table table;
  table.name = name;
  table.columns = trace.columns;
  table.data = trace.data;
  return table;
}

void AddIntegratorMetrics(const ode::IntegrationSummary& s, Metrics* m) {
  m->Add("integrator_steps_count", static_cast<double>(s.accepted_steps));
  m->Add("integrator_rejected_steps_count", static_cast<double>(s.rejected_steps));
  m->Add("rhs_evaluations_count", static_cast<double>(s.rhs_evaluations));
}

}  // namespace railopt::pneumatic::internal
