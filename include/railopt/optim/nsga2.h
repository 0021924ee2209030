// NSGA-II (Deb, Pratap, Agarwal, Meyarivan, IEEE TEC 6(2), 2002) for problems
// with objective_count() >= 2: simulated binary crossover, polynomial mutation,
// binary tournament on (rank, crowding distance), elitist (mu + lambda) survival
// by non-dominated sorting, Deb's constrained domination (feasible beats
// infeasible, lower total violation among infeasible points, failed evaluations
// worst). Variables live in the unit box and are mapped linearly to the
// problem's bounds. Each generation is ONE batch through BatchEvaluator.
//
// Determinism: the random stream of generation g is std::mt19937_64 seeded by a
// hash of (seed, g), with our own [0, 1) conversion, and batches return in input
// order; the run is a function of (problem, options) only, identical for 1 and N
// threads. That is what resume relies on: the study runner's recorder
// (include/railopt/runner/record/recording_problem.h) answers the points of a killed run from its
// record, and the run continues exactly as the uninterrupted one did.
//
// Stop: the problem's ShouldStop() (and a caller's StopRequest, if set) is
// asked before each generation, and by the batch evaluator before each point.
// A generation cut short keeps the children it evaluated; the run then ends
// (kStopped) with the front of what it evaluated. See docs/pareto.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <railopt/optim/pareto.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

struct Nsga2Options {
  // Individuals per generation; a multiple of 4 (Deb's mating scheme takes
  // parents four at a time), >= 8.
  int population = 100;
  // Budget in evaluations, the initial population included. Only whole
  // generations run: max_evaluations / population generations (>= 1).
  int max_evaluations = 10000;
  std::uint64_t seed = 1;
  // Probability that a pair of parents is recombined (else copied), in [0, 1].
  double crossover_probability = 0.9;
  // SBX distribution index eta_c in [1, 100]: larger keeps children near parents.
  double crossover_eta = 15.0;
  // Probability that one variable is mutated, in [0, 1]; 0 means 1 / dimension.
  double mutation_probability = 0.0;
  // Polynomial mutation distribution index eta_m in [1, 100].
  double mutation_eta = 20.0;
  // A constraint g is satisfied when g <= constraint_tolerance (and |h| <= it).
  double constraint_tolerance = 1.0e-6;
  // false: the front is the non-dominated set of the final population (at most
  // `population` designs). true: of every evaluation of the run (never worse,
  // possibly many more designs).
  bool archive = false;
  // Hypervolume reference point, one entry per objective; empty: not computed.
  std::vector<double> reference_point;
  int threads = 0;  // 0: all cores
  // true: a child whose design is bit for bit one of its parents' (no
  // crossover and no mutation hit it: ~6 % of the children), or an earlier
  // child's of the same generation, takes that result instead of a second
  // model evaluation. It still counts as an evaluation of the budget, so the
  // run and its front are those of a run with false; only the model is called
  // less (and a recorder inside the problem sees each design once).
  bool reuse_repeated_designs = true;
  // A warm start: unit-box points that replace the first members of
  // generation 0's Latin hypercube (at most `population`; each of the
  // problem's dimension, inside the box). Empty: the hypercube alone.
  std::vector<std::vector<double>> initial_points;

  bool IsValid(std::string* error) const;
};

// A caller's stop predicate, asked before each generation after the first
// together with the problem's ShouldStop(); true ends the run (kStopped) with
// the front of the generations done so far. Problem::ShouldStop() is the stop
// request every driver honours; this one is for callers that have no problem
// of their own to carry it.
using StopRequest = std::function<bool()>;

class Nsga2 {
 public:
  // Throws UserError for invalid options, a problem with fewer than 2
  // objectives, or a reference point of the wrong size.
  Nsga2(const Problem& problem, Nsga2Options options);

  void set_stop_request(StopRequest stop) { stop_ = std::move(stop); }

  // Runs to the budget (or the stop request).
  ParetoSummary Run();

 private:
  bool StopRequested() const { return (stop_ && stop_()) || problem_.ShouldStop(); }

  const Problem& problem_;
  Nsga2Options options_;
  StopRequest stop_;
};

// One call: Nsga2(problem, options).Run().
ParetoSummary MinimizeNsga2(const Problem& problem, const Nsga2Options& options);

}  // namespace railopt::optim
