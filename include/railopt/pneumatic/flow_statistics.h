// The servovalve's flows averaged over the chambers' random pressures: the
// statistical (random-input) linearization of the actuator's orifice flows
// (docs/full-car-pneumatic.md, "Chamber pressures").
//
// With the valve area A and the chambers' pressure difference p_d = P_a - P_b
// jointly Gaussian with zero means, and P_a = P_m + p_d / 2, P_b = P_m - p_d / 2
// about a mean pressure P_m, the flows of eqs 4.4.10-4.4.12 (or ISO 6358) are
// replaced by their best linear estimate in (A, p_d): the regression of the
// driving flow G = (W_a - W_b) / 2 on (A, p_d), which for Gaussian inputs is
// the expectation of its gradient (Bussgang, Price). The mean pressure is the
// one at which the chambers' mean net inflow E[W_a + W_b] vanishes. Near the
// supply the filling chamber's flow collapses and near the exhaust the vented
// one does, so a large pressure excursion lowers the flow gain, adds a leak
// (K_p < 0: the open valve pulls p_d toward 0) and moves P_m below the
// small-signal operating point. A chamber pressure beyond the supply or the
// exhaust is held at it.
#pragma once

#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {

// The Gaussian signals of one actuator.
struct ChamberSignals {
  double rms_pressure_difference = 0.0;  // sigma of p_d, psi >= 0
  double correlation = 0.0;              // of A and p_d, in [-1, 1]
};

// The linearized flows at those signals. Every flow is proportional to the
// area, so the gains do not depend on the area's rms, and the leak and the
// supply flow are per unit of it.
struct ChamberFlowStatistics {
  double mean_pressure = 0.0;  // P_m, psia: where E[W_a + W_b] = 0
  // d G / d A: weight flow driving p_d per unit area, lbf/s/in^2 (the small-
  // signal value is ActuatorOperatingPoint::flow_gain()).
  double flow_gain = 0.0;
  // d G / d p_d per in^2 of rms area: lbf/s/psi/in^2, <= 0 (a leak).
  double leak_per_rms_area = 0.0;
  // E[supply flow] / E|A|: the supply's weight flow per unit of mean absolute
  // area, lbf/s/in^2 (the small-signal value is ActuatorOperatingPoint::fill_gain).
  double supply_gain = 0.0;
  // The chambers' mean net inflow E[W_a + W_b] per in^2 of rms area (lbf/s/in^2)
  // at mean_pressure, and its slope per psi: 0 at the mean pressure's solution.
  double mean_inflow = 0.0, inflow_slope = 0.0;
};

// The statistics for signals `s` at the mean pressure `mean_pressure` (psia,
// inside the supply's range), whether or not the mean inflow vanishes there.
// `valve` without failure; its saturation is not applied (the area's
// statistics are the caller's).
ChamberFlowStatistics GaussianChamberFlowsAt(const ServoValve& valve,
                                             const SupplyConditions& supply,
                                             const ChamberSignals& s, double mean_pressure);
// Newton's step on the mean inflow from `at`, kept inside the supply's range.
double NextMeanPressure(const ChamberFlowStatistics& at, const SupplyConditions& supply);
// The statistics at the mean pressure where the mean inflow vanishes, searched
// from `pressure_guess` (psia; the last solution, or the small-signal point).
ChamberFlowStatistics GaussianChamberFlows(const ServoValve& valve, const SupplyConditions& supply,
                                           const ChamberSignals& s, double pressure_guess);

}  // namespace railopt::pneumatic
