// Valve-actuator assembly with the force loop and a prescribed stroke (section
// 4.5b): VALVE.FOR (appendix C, step in the desired force, no stroke) and
// STROKE.FOR (appendix D, sinusoidal stroke velocity, constant desired force).
//
// Desired force F_d(t) = F_p cos(2 pi f_d t) for t >= 0 (f_d = 0: a step of F_p);
// stroke velocity v(t) = V_p cos(2 pi f_s t) (VALVE.FOR: V_p = 0). States: y_ac (in),
// P_a, P_b (psia), and with the spool valve's first-order response
// (valve.bandwidth_hz > 0) the spool area s (in^2, s(0) = 0). The same valve,
// failure and feedback models as AIRMASS.
#pragma once

#include <string>

#include <railopt/ode/integration.h>
#include <railopt/pneumatic/chamber.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/single_mass.h>
#include <railopt/pneumatic/statistics.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {

struct ValveActuatorOptions {
  ActuatorGeometry geometry;
  double polytropic_n = 1.4;        // [1, 1.4]
  double initial_pressure = 117.2;  // psia > 0
  GasProperties gas;
  SupplyConditions supply;
  ValveOptions valve;
  ForceFeedback feedback = ForceFeedback::kLoadCell;
  Failure failure = Failure::kNone;
  double kf = 0.0003;              // in^2/lbf >= 0
  double desired_force = 0.0;      // F_p, lbf
  double desired_frequency = 0.0;  // f_d, Hz >= 0 (0 = step)
  double stroke_velocity = 0.0;    // V_p, in/s
  double stroke_frequency = 1.0;   // f_s, Hz > 0
  bool fortran_pi = true;          // w = 2*3.14*f as in the FORTRAN
  double duration = 0.5;           // s > 0
  double dt = 0.0005;              // s > 0
  IntegratorKind integrator = IntegratorKind::kDysysRk4;
  ode::AdaptiveOptions adaptive;
  double rise_fraction = 0.95;  // of the step, (0, 1)
  bool record_trace = false;

  bool IsValid(std::string* error) const;
};

struct ValveActuatorResult {
  bool ok = true;
  std::string reason;
  bool infeasible = false;
  // Time (s) at which the force first reaches rise_fraction of the step
  // (interpolated between samples); < 0 if never.
  double rise_time = -1.0;
  RunningStats force, area, supply_flow, stroke, stroke_velocity;
  double final_force = 0.0;
  ode::IntegrationSummary integration;
  Trace trace;
};

ValveActuatorResult SimulateValveActuator(const ValveActuatorOptions& options);

}  // namespace railopt::pneumatic
