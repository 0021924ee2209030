// Pareto machinery shared by the multi-objective drivers (NSGA-II, the
// epsilon-constraint method): domination, constrained domination (Deb 2002),
// non-dominated sorting, crowding distance, the ParetoFront of a set of
// evaluations, exact hypervolume in 1, 2 and 3 objectives, and the summary
// both drivers return. Every objective is minimized. See docs/pareto.md.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <railopt/core/enum_names.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

// a dominates b: a_i <= b_i for every objective and a_i < b_i for at least one.
// Both vectors must have the same size.
bool Dominates(const std::vector<double>& a, const std::vector<double>& b);

// Sum of the positive constraint parts and |equality| of an evaluation (Deb's
// constraint violation, unnormalized); 0 when every g <= tolerance and every
// |h| <= tolerance; +inf for a failed evaluation.
double TotalViolation(const FitnessResult& r, double tolerance);

// Deb's constrained domination (Deb, Pratap, Agarwal, Meyarivan 2002, sec. VI):
// a feasible point dominates an infeasible one; between infeasible points the
// lower total violation dominates; between feasible points Dominates() on the
// objectives decides. A failed evaluation (not ok()) is worse than every
// evaluation that did not fail, and two failed evaluations do not dominate each
// other. `tolerance` is the constraint tolerance of FitnessResult::Feasible.
bool ConstrainedDominates(const FitnessResult& a, const FitnessResult& b, double tolerance);

// Non-dominated sorting under ConstrainedDominates: fronts[0] holds the indices
// of the points no other point dominates, fronts[1] those dominated only by
// fronts[0], and so on. Indices inside a front are ascending. Feasible points
// are sorted with Deb's fast non-dominated sort (O(M N^2)), infeasible ones by
// total violation (equal violations share a front), failed ones form the last
// front.
std::vector<std::vector<size_t>> NonDominatedSort(const std::vector<FitnessResult>& results,
                                                  double tolerance);
// The same on plain objective vectors (all treated as feasible).
std::vector<std::vector<size_t>> NonDominatedSort(
    const std::vector<std::vector<double>>& objectives);

// Crowding distance (Deb 2002, sec. III-B) of the members of one front, in the
// order of `front`: the sum over objectives of the normalized gap between each
// point's neighbours; +inf for the extreme points of each objective. Points
// without objectives (failed evaluations) get 0. Ties in an objective are
// broken by index, so the result does not depend on the sort's stability.
std::vector<double> CrowdingDistance(const std::vector<std::vector<double>>& objectives,
                                     const std::vector<size_t>& front);

// Exact hypervolume (Lebesgue measure) of the region dominated by `points` and
// bounded by `reference` (every objective minimized). Only points strictly
// better than the reference in every objective contribute; dominated points and
// duplicates are allowed. 1, 2 and 3 objectives (3: slicing along the third
// objective with a 2-D sweep per slice, O(N^2)); throws UserError for more.
double Hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& reference);

// The non-dominated designs of a set of evaluations.
struct ParetoFront {
  std::vector<std::vector<double>> points;      // designs, problem coordinates
  std::vector<std::vector<double>> objectives;  // their objective vectors
  std::vector<FitnessResult> results;           // their full evaluations (metrics)
  // true: every design is feasible (non-dominated among the feasible points).
  // false: no feasible point was evaluated; the front holds the designs of least
  // total violation instead, so that a report can show how close the study came.
  // An empty front (every evaluation failed) is infeasible.
  bool feasible = false;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }

  // Builds the front of evaluations (points[i], results[i]). Designs with the
  // same objective vector are kept once (the first in input order). The front
  // is ordered by the first objective, then the second, ...
  static ParetoFront FromEvaluations(const std::vector<std::vector<double>>& points,
                                     const std::vector<FitnessResult>& results, double tolerance);
};

// The knee of a front given by its objective vectors (all of one size): with
// each objective normalized to [0, 1] over the front, the design farthest
// below the hyperplane through the extremes, i.e. the smallest sum of
// normalized objectives (for a front whose extremes are the unit vectors'
// corners the two coincide; Das 1999, Branke et al. 2004). An objective
// without spread counts 0. The first such design on a tie; 0 for an empty
// front.
size_t KneeIndex(const std::vector<std::vector<double>>& objectives);

// How a front is searched: a pareto study's [optimizer] method (read by its
// names table, core/enum_names.h) and its summary's "method".
enum class ParetoMethod { kNsga2, kEpsilon };
inline constexpr EnumName<ParetoMethod> kParetoMethodNames[] = {
    {ParetoMethod::kNsga2, "nsga2"}, {ParetoMethod::kEpsilon, "epsilon"}};
constexpr std::span<const EnumName<ParetoMethod>> EnumNames(ParetoMethod) {
  return kParetoMethodNames;
}
const char* ToString(ParetoMethod method);

enum class ParetoTermination {
  kBudgetExhausted,  // the evaluation budget was spent (NSGA-II's normal end)
  kCompleted,        // every subproblem was solved (epsilon-constraint)
  kStopped,          // the caller's stop request (wall time, Ctrl-C) ended the run early
  kNoFeasiblePoint,  // no evaluated point satisfied the constraints
};
// The summary's termination names: "budget-exhausted", "completed", "stopped",
// "no-feasible-point".
const char* ToString(ParetoTermination termination);

// The outcome of a multi-objective run, whichever method produced it.
struct ParetoSummary {
  std::string algorithm;  // "nsga2" or "epsilon-constraint (<subproblem algorithm>)"
  ParetoTermination termination = ParetoTermination::kNoFeasiblePoint;
  std::string message;
  // Evaluations in this run, repeated designs included; points skipped on a
  // stop request are not evaluations.
  int evaluations = 0;
  // Repeats of a design already evaluated in this run, answered from that
  // evaluation (NSGA-II: Nsga2Options::reuse_repeated_designs); counted in
  // `evaluations`, not computed again.
  int repeated_evaluations = 0;
  int failed_evaluations = 0;  // not ok(): failed (skipped points are not evaluations)
  int generations = 0;         // NSGA-II generations (initial population included); subproblems
  double wall_time_s = 0.0;
  ParetoFront front;
  std::vector<double> reference_point;  // empty: no hypervolume
  double hypervolume = 0.0;             // of `front` against reference_point; NaN without one

  // Sets `front` and its hypervolume: against reference_point, 0 for an
  // infeasible front, NaN without a reference point.
  void SetFront(ParetoFront new_front);

  std::string BriefReport() const;
  std::string FullReport() const;  // brief report, message and the front's designs
};

// Checks a reference point against the objective count; "" when valid.
std::string CheckReferencePoint(const std::vector<double>& reference, size_t objectives);

}  // namespace railopt::optim
