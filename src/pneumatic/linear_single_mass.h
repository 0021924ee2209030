// The single-mass vehicle of AIRMASS.FOR (single_mass.h) with the pneumatic
// actuator replaced by its small-signal linearization (LinearActuator at the
// saturation gain N = 1): the airmass model's actuator.mode = "pneumatic-linear",
// the check that the linearization used by the frequency-domain models matches
// the nonlinear engine at small input (input.scale = 0.1).
//
// States: y_c (in), v_c (in/s) and the actuator's states xi (p_d = P_a - P_b,
// and the spool area with a finite valve bandwidth). Stroke y = y_c - y_t; the
// desired force F_des = cv v_c + ca a_c is explicit because the realization has
// no command-to-force feedthrough (F = c xi + d_y y), so
// a_c = (k_sy (y_t - y_c) + c_sy (v_t - v_c) + F) / M.
//
// The result has SimulateSingleMass's statistics with the same semantics (one
// sample per dt, RunningStats, peaks over t >= peak_after):
//   force        F, the force perturbation about the operating force 0
//   area         A, the effective valve area of the realization (no saturation)
//   supply flow  fill_gain |A| (the filling chamber's orifice at P_0), lbm/s
//   pressures    P_0 +- p_d / 2, P_0 the operating pressure (the run starts there,
//                whatever initial_pressure says)
// Integrators: adaptive (Dormand-Prince, dense output) and rk4 as the nonlinear
// run; dysys-rk4 runs the continuous RK4 (a linear state space has no
// once-per-step block to hold).
#pragma once

#include <string>

#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/pneumatic/single_mass.h>

namespace railopt::pneumatic {

// The linearized actuator of a single mass's options (geometry, n, gas, supply,
// valve, feedback, kf).
LinearActuatorOptions LinearActuatorOptionsOf(const SingleMassOptions& options);

// SingleMassOptions::IsValid plus what the linearization needs: a spool valve and
// no failure state other than none or zero-command (F_des = 0). `mode` is ignored.
bool IsValidLinearSingleMass(const SingleMassOptions& options, std::string* error);

// Options must be valid (IsValidLinearSingleMass; checked).
SingleMassResult SimulateLinearSingleMass(const SingleMassOptions& options);

}  // namespace railopt::pneumatic
