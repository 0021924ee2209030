// Single-mass active vehicle (AIRMASS.FOR, appendix E; section 4.5c): half a
// carbody on the passive secondary (k_sy, c_sy) with a double-acting pneumatic
// actuator between carbody and truck, driven by the six-sine truck input. The
// actuator is passive (none), ideal (force = desired force) or pneumatic (valve,
// chambers, force loop).
//
// States: y_c (in), v_c (in/s), P_a, P_b (psia), and with the spool valve's
// first-order response (valve.bandwidth_hz > 0) the spool area s (in^2, s(0) = 0).
// Internal units throughout.
#pragma once

#include <string>
#include <vector>

#include "../../../src/pneumatic/truck_input.h"
#include <railopt/ode/integration.h>
#include <railopt/pneumatic/chamber.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/statistics.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {

enum class ActuatorMode { kPassive, kIdeal, kPneumatic };

enum class IntegratorKind {
  kDysysRk4,  // fixed-step RK4 with DYSYS' once-per-step block (the FORTRAN's results)
  kRk4,       // fixed-step continuous RK4
  kAdaptive,  // Dormand-Prince 5(4), error controlled, continuous model
};

struct SingleMassOptions {
  ActuatorMode mode = ActuatorMode::kPneumatic;
  // Table 4.5.3, internal units: 1200 slug = 100 lbf-s^2/in (AIRMASS.FOR's MC).
  double mass = 100.0;        // M_c, lbf-s^2/in > 0
  double stiffness = 2500.0;  // k_sy, lbf/in >= 0
  double damping = 200.0;     // c_sy, lbf-s/in >= 0
  // Desired force F_des = cv v_c + ca a_c (AIRMASS.FOR: KD(2), KD(3); the thesis'
  // feedback form has both negative: -750 lbf-s/in, -33.3 lbf-s^2/in).
  double cv = -750.0;
  double ca = -33.3;
  double kf = 0.0003;  // force-loop gain k_f, in^2/lbf >= 0 (eq: A = k_f (F_des - F_meas))
  ActuatorGeometry geometry;
  double polytropic_n = 1.4;        // n of eq 4.4.8, [1, 1.4]
  double initial_pressure = 117.2;  // P_ai = P_bi, psia > 0 (Table 4.5.1)
  GasProperties gas;
  SupplyConditions supply;
  ValveOptions valve;
  ForceFeedback feedback = ForceFeedback::kLoadCell;
  Failure failure = Failure::kNone;
  TruckInput input;
  double duration = 6.3;  // s > 0 (section 4.5c)
  double dt = 0.0005;     // step (fixed-step) or sample interval (adaptive), s > 0
  // Peaks are taken over t >= peak_after (s >= 0): at t = 0 the desired force
  // jumps from zero while the chamber pressures are equal, a start-up spike the
  // thesis' peak values exclude (docs/pneumatic.md, "peak A_eff").
  double peak_after = 0.05;
  IntegratorKind integrator = IntegratorKind::kDysysRk4;
  ode::AdaptiveOptions adaptive;
  bool record_trace = false;

  bool IsValid(std::string* error) const;
};

// A time trace: one row per sample.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // data[column][row]
};

struct SingleMassResult {
  bool ok = true;
  std::string reason;       // why the run failed
  bool infeasible = false;  // failed for the design (stroke beyond the actuator), not numerics
  RunningStats carbody_displacement, truck_displacement, stroke, stroke_velocity, force,
      desired_force, area, supply_flow, accel, pressure_a, pressure_b;
  // The same quantities over t >= peak_after (for their peaks).
  PeakTracker settled_stroke, settled_force, settled_area, settled_flow, settled_accel;
  ode::IntegrationSummary integration;
  Trace trace;
};

SingleMassResult SimulateSingleMass(const SingleMassOptions& options);

// The trace columns of a single-mass run (this one and the linearized one),
// with room for steps + 1 rows.
void StartSingleMassTrace(long steps, Trace* trace);

// The end of a single-mass run (this one and the linearized one): the sample
// statistics, fed in the order of SingleMassResult's RunningStats members
// (carbody displacement .. pressure b) and of its settled peaks (stroke,
// force, area, flow, accel), unpacked into `result`, and an integrator
// failure turned into a failed result.
void FinishSingleMassResult(const RunningStatsBlock<11>& stats, const PeakBlock<5>& settled,
                            SingleMassResult* result);

}  // namespace railopt::pneumatic
