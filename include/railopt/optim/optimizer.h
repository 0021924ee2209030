// Minimizing a Problem: NLopt (any algorithm by name) or Ipopt, multi-start from
// seeded random points, variables scaled to the unit box, gradients by parallel
// finite differences (or the problem's own), failed evaluations treated as
// infeasible points. Results are identical for 1 and N threads with the same seed.
// A stop request (Problem::ShouldStop()) ends every run before its next
// evaluation: NLopt by a forced stop, Ipopt from its intermediate callback.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <railopt/optim/problem.h>

namespace railopt::optim {

struct OptimizerOptions {
  // "nlopt:<NAME>" with NAME any NLopt algorithm (LN_COBYLA, LN_BOBYQA, GN_DIRECT_L,
  // GN_CRS2_LM, GN_ISRES, G_MLSL_LDS, LD_SLSQP, LD_MMA, ...), or "ipopt".
  std::string algorithm = "nlopt:LN_COBYLA";
  // Independent runs from seeded uniform random points of the box; run k starts
  // from point k of UniformSamples(starts, n, seed).
  int starts = 1;
  std::uint64_t seed = 1;
  // Budget over all starts, finite-difference evaluations included.
  int max_evaluations = 2000;
  // Stopping tolerances of each run (relative, in the unit box / objective).
  double xtol_rel = 1.0e-6;
  double ftol_rel = 1.0e-10;
  // A point is feasible when every constraint g <= constraint_tolerance.
  double constraint_tolerance = 1.0e-6;
  // Central-difference step in the unit box for algorithms that need gradients.
  double finite_difference_step = 1.0e-6;
  // Quadratic penalty weight for algorithms without constraint support:
  // f + penalty * sum(max(0, g)^2).
  double penalty = 1.0e4;
  int threads = 0;  // 0: all cores

  bool IsValid(std::string* error) const;
};

// How Minimize ended, over all its starts.
enum class TerminationType {
  kConverged,        // a run met its tolerances and a feasible point was found
  kBudgetExhausted,  // max_evaluations reached; best feasible point reported
  kNoFeasiblePoint,  // no evaluated point satisfied the constraints
  kFailure,          // the algorithm itself failed (bad options, roundoff)
  kStopped,          // the problem's stop request ended a run early; best feasible point reported
};
// The summary's termination names: "converged", "budget-exhausted",
// "no-feasible-point", "failure", "stopped".
const char* ToString(TerminationType type);

// How one run (one start) ended: NLopt's or Ipopt's own return code, one enum
// for both.
enum class RunTermination {
  kSuccess,
  kStopvalReached,
  kFtolReached,  // NLopt's, or Ipopt's Solved_To_Acceptable_Level
  kXtolReached,  // NLopt's, or Ipopt's Search_Direction_Becomes_Too_Small
  kMaxevalReached,
  kMaxtimeReached,
  kBudgetExhausted,  // the run's share of max_evaluations was spent
  kStopped,          // the problem's stop request ended (or kept from starting) the run
  kRoundoffLimited,
  kInfeasibleProblem,
  kRestorationFailed,
  kStepComputationError,
  kInvalidNumber,
  kInvalidArgs,
  kOutOfMemory,
  kInitializationFailed,  // Ipopt did not initialize
  kFailure,
  kUnknown,  // an NLopt code railopt does not know
};
// Names as NLopt's codes read in lower case ("ftol-reached", "stopped", ...).
const char* ToString(RunTermination termination);
// success, stopval, ftol or xtol reached: the run met its tolerances.
bool Converged(RunTermination termination);

struct StartSummary {
  int index = 0;
  std::vector<double> initial_x;
  std::vector<double> best_x;
  FitnessResult best;
  int evaluations = 0;
  int failed_evaluations = 0;
  RunTermination termination = RunTermination::kFailure;
  std::string failure;  // kFailure from an exception: its message

  // The termination as the run's report line shows it ("failure: <message>").
  std::string TerminationText() const;
};

struct OptimizationSummary {
  TerminationType termination = TerminationType::kFailure;
  std::string message;
  std::string algorithm;
  int evaluations = 0;
  int failed_evaluations = 0;
  double wall_time_s = 0.0;
  std::vector<double> best_x;  // problem coordinates
  FitnessResult best;
  bool found_feasible = false;
  bool stopped = false;  // a stop request ended a run (or kept it from starting)
  std::vector<StartSummary> starts;

  std::string BriefReport() const;
  std::string FullReport() const;
};

// Throws UserError for invalid options or an unknown algorithm name.
OptimizationSummary Minimize(const Problem& problem, const OptimizerOptions& options);

// True when a is a better point than b: feasible beats infeasible, then lower
// objective among feasible points, lower violation among infeasible ones, and
// a failed evaluation over a point skipped on a stop request.
bool Better(const FitnessResult& a, const FitnessResult& b, double tolerance);

}  // namespace railopt::optim
