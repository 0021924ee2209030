// The epsilon-constraint method (Haimes, Lasdon, Wismer 1971; Chankong & Haimes
// 1983) for problems with 2 or 3 objectives: minimize objective 1 subject to
// objective_k <= eps_k (k >= 2) and the problem's own constraints, for a grid of
// eps values spanning the payoff table (found by first minimizing each
// objective alone). Each subproblem is a single-objective optim::Minimize run
// (NLopt or Ipopt); subproblems run in parallel, one per thread (Ipopt: one at a
// time, each using every thread for its finite differences). Deterministic for
// 1 and N threads. See docs/pareto.md for when to prefer it over NSGA-II.
#pragma once

#include <string>
#include <vector>

#include <railopt/optim/optimizer.h>
#include <railopt/optim/pareto.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

struct EpsilonConstraintOptions {
  // Solver of the anchor runs and subproblems: algorithm, starts, seed (run j
  // uses seed + j), tolerances, penalty and finite-difference step are taken
  // from here; max_evaluations and threads are set per run by this driver.
  // The eps constraints are scaled by the objective's payoff range, so the
  // subproblem's constraint_tolerance is relative to that range.
  OptimizerOptions subproblem;
  // eps levels per constrained objective, endpoints of the payoff range
  // included: 2 objectives give `levels` subproblems, 3 give levels^2. >= 2.
  int levels = 20;
  // Total budget over the anchor runs (one per objective) and the subproblems,
  // split equally among them.
  int max_evaluations = 20000;
  // Hypervolume reference point, one entry per objective; empty: not computed.
  std::vector<double> reference_point;
  int threads = 0;  // parallel subproblems; 0: all cores

  bool IsValid(std::string* error) const;
};

// Throws UserError for invalid options, a problem without 2 or 3 objectives,
// or a reference point of the wrong size. The front is the non-dominated set
// of the anchor and subproblem solutions (feasible for the problem's own
// constraints); `generations` counts the subproblems solved. A stop request
// (Problem::ShouldStop()) ends the runs in progress, starts no other one and
// builds no eps grid if it came during the anchor runs: the front is that of
// the points evaluated so far, the termination kStopped.
ParetoSummary MinimizeEpsilonConstraint(const Problem& problem,
                                        const EpsilonConstraintOptions& options);

}  // namespace railopt::optim
