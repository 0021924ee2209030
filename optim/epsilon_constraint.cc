#include "optim/epsilon_constraint.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "optim/batch_evaluator.h"

namespace railopt::optim {
namespace {

// min objective `minimized` of the wrapped problem subject to its constraints
// and (f_k - eps_k) / scale_k <= 0 for each bounded objective k. The full
// objective vector is kept in the result, so the driver can rebuild the
// multi-objective evaluation of any point.
class EpsilonSubproblem final : public Problem {
 public:
  struct Bound {
    size_t objective;
    double eps;
    double scale;  // > 0: the objective's payoff range
  };

  // owned: a clone the subproblem owns (kBasic problems, one per subproblem so
  // that parallel subproblems never share an instance); else `inner` is shared.
  EpsilonSubproblem(const Problem& inner, std::unique_ptr<Problem> owned, size_t minimized,
                    std::vector<Bound> bounds)
      : owned_(std::move(owned)),
        inner_(owned_ ? *owned_ : inner),
        minimized_(minimized),
        bounds_(std::move(bounds)) {}

  std::string name() const override { return inner_.name() + " (epsilon subproblem)"; }
  size_t dimension() const override { return inner_.dimension(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  size_t constraint_count() const override { return inner_.constraint_count() + bounds_.size(); }
  size_t equality_constraint_count() const override { return inner_.equality_constraint_count(); }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    FitnessResult r = inner_.Fitness(x);
    if (!r.ok) return r;
    RAILOPT_CHECK(r.objectives.size() == inner_.objective_count(),
                  "a multi-objective problem must fill objective_count() objectives");
    r.objective = r.objectives[minimized_];
    for (const Bound& b : bounds_)
      r.constraints.push_back((r.objectives[b.objective] - b.eps) / b.scale);
    return r;
  }
  ThreadSafety thread_safety() const override { return inner_.thread_safety(); }
  std::unique_ptr<Problem> Clone() const override {
    return std::make_unique<EpsilonSubproblem>(inner_, inner_.Clone(), minimized_, bounds_);
  }

 private:
  std::unique_ptr<Problem> owned_;
  const Problem& inner_;
  size_t minimized_;
  std::vector<Bound> bounds_;
};

// One single-objective run: anchor (minimize objective k alone) or subproblem.
struct Run {
  size_t minimized = 0;
  std::vector<EpsilonSubproblem::Bound> bounds;
  OptimizationSummary summary;
};

// Solves every run in `runs`, in parallel where the solver allows it.
void SolveAll(const Problem& problem, const EpsilonConstraintOptions& options, int budget,
              int first_seed_index, std::vector<Run>* runs) {
  const bool ipopt = options.subproblem.algorithm == "ipopt";
  const int threads = ResolveThreads(options.threads);
  // kNone problems and Ipopt (MUMPS is not thread-safe) run one subproblem at
  // a time; each run then uses every thread for its finite differences.
  const bool parallel = !ipopt && problem.thread_safety() != ThreadSafety::kNone && threads > 1;
  const int team = parallel ? threads : 1;
  // kBasic problems: one clone per thread, made here serially, so that Clone()
  // is never called concurrently on one instance and parallel subproblems never
  // share one.
  std::vector<std::unique_ptr<Problem>> clones;
  if (problem.thread_safety() == ThreadSafety::kBasic) {
    for (int t = 0; t < team; ++t) clones.push_back(problem.Clone());
  }
  const int count = static_cast<int>(runs->size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (int j = 0; j < count; ++j) {
    Run& run = (*runs)[static_cast<size_t>(j)];
    const Problem& instance =
        clones.empty() ? problem : *clones[static_cast<size_t>(omp_get_thread_num())];
    const EpsilonSubproblem subproblem(instance, nullptr, run.minimized, run.bounds);
    OptimizerOptions sub = options.subproblem;
    sub.max_evaluations = budget;
    sub.seed = options.subproblem.seed + static_cast<std::uint64_t>(first_seed_index + j);
    sub.threads = parallel ? 1 : threads;
    run.summary = Minimize(subproblem, sub);
  }
}

// The problem's own evaluation of a run's best point: the eps constraints
// (appended last) removed.
FitnessResult Original(const FitnessResult& best, size_t constraint_count) {
  FitnessResult r = best;
  if (r.ok) r.constraints.resize(constraint_count);
  return r;
}

}  // namespace

bool EpsilonConstraintOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  OptimizerOptions sub = subproblem;
  sub.max_evaluations = std::max(sub.max_evaluations, sub.starts);
  if (!sub.IsValid(error)) return false;
  if (levels < 2) return fail("levels must be >= 2");
  for (double r : reference_point) {
    if (!std::isfinite(r)) return fail("reference_point entries must be finite numbers");
  }
  return true;
}

ParetoSummary MinimizeEpsilonConstraint(const Problem& problem,
                                        const EpsilonConstraintOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw UserError(SourceLocation{}, "optimizer", error);
  const size_t m = problem.objective_count();
  if (m < 2 || m > 3) {
    throw UserError(SourceLocation{}, "objectives",
                    "the epsilon-constraint method needs 2 or 3 objectives, the problem has " +
                        std::to_string(m));
  }
  error = CheckReferencePoint(options.reference_point, m);
  if (!error.empty()) throw UserError(SourceLocation{}, "reference_point", error);
  const auto start_time = std::chrono::steady_clock::now();
  const size_t levels = static_cast<size_t>(options.levels);
  const size_t grid = m == 2 ? levels : levels * levels;
  const int budget = options.max_evaluations / static_cast<int>(m + grid);
  if (budget < options.subproblem.starts) {
    throw UserError(SourceLocation{}, "max_evaluations",
                    "budget of " + std::to_string(options.max_evaluations) +
                        " evaluations leaves " + std::to_string(budget) + " per run for " +
                        std::to_string(m + grid) + " runs; need at least one per start");
  }
  const double tolerance = options.subproblem.constraint_tolerance;
  const size_t own_constraints = problem.constraint_count();

  ParetoSummary summary;
  summary.algorithm = "epsilon-constraint (" + options.subproblem.algorithm + ")";
  summary.reference_point = options.reference_point;

  // 1. Anchors: each objective minimized alone gives the payoff table.
  std::vector<Run> anchors(m);
  for (size_t k = 0; k < m; ++k) anchors[k].minimized = k;
  SolveAll(problem, options, budget, 0, &anchors);
  std::vector<double> low(m, std::numeric_limits<double>::infinity());
  std::vector<double> high(m, -std::numeric_limits<double>::infinity());
  bool anchors_ok = true;
  for (const Run& run : anchors) {
    const FitnessResult& best = run.summary.best;
    if (!best.ok || !Original(best, own_constraints).Feasible(tolerance)) {
      anchors_ok = false;
      continue;
    }
    for (size_t k = 0; k < m; ++k) {
      low[k] = std::min(low[k], best.objectives[k]);
      high[k] = std::max(high[k], best.objectives[k]);
    }
  }

  // 2. The eps grid over objectives 2..m, payoff range endpoints included.
  std::vector<Run> subproblems;
  if (anchors_ok) {
    for (size_t cell = 0; cell < grid; ++cell) {
      Run run;
      run.minimized = 0;
      size_t rest = cell;
      for (size_t k = 1; k < m; ++k) {
        const double t = static_cast<double>(rest % levels) / static_cast<double>(levels - 1);
        rest /= levels;
        const double range = high[k] - low[k];
        run.bounds.push_back({k, low[k] + t * range, range > 0.0 ? range : 1.0});
      }
      subproblems.push_back(std::move(run));
    }
    SolveAll(problem, options, budget, static_cast<int>(m), &subproblems);
  }

  // 3. The front: non-dominated set of every run's best point.
  std::vector<std::vector<double>> points;
  std::vector<FitnessResult> results;
  // A subproblem whose eps box is empty (with 3 objectives many grid cells ask
  // for an unattainable pair of levels) returns its least-violating point,
  // which need not be Pareto-optimal: only subproblems that met their eps
  // constraints contribute. Anchors always do.
  int unattainable = 0;
  for (const auto* runs : {&anchors, &subproblems}) {
    for (const Run& run : *runs) {
      summary.evaluations += run.summary.evaluations;
      summary.failed_evaluations += run.summary.failed_evaluations;
      if (run.summary.best_x.empty()) continue;
      if (!run.bounds.empty() && !run.summary.found_feasible) {
        ++unattainable;
        continue;
      }
      points.push_back(run.summary.best_x);
      results.push_back(Original(run.summary.best, own_constraints));
    }
  }
  summary.generations = static_cast<int>(subproblems.size());
  summary.SetFront(ParetoFront::FromEvaluations(points, results, tolerance));
  std::ostringstream message;
  if (!summary.front.feasible) {
    summary.termination = ParetoTermination::kNoFeasiblePoint;
    message << "no feasible design found";
  } else {
    summary.termination = ParetoTermination::kCompleted;
    message << m << " anchor runs and " << subproblems.size() << " subproblems (" << unattainable
            << " with no feasible point for their eps levels)";
  }
  if (!anchors_ok) message << "; an anchor run found no feasible point, so no eps grid was built";
  message << "; " << budget << " evaluations per run";
  summary.message = message.str();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

}  // namespace railopt::optim
