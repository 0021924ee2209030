#include <railopt/optim/epsilon_constraint.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include <railopt/core/error.h>
#include <railopt/optim/batch_evaluator.h>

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
    if (!r.ok()) return r;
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
  bool ShouldStop() const override { return inner_.ShouldStop(); }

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

// The summary of a run a stop request kept from starting: nothing evaluated.
OptimizationSummary NotStarted(const OptimizerOptions& options) {
  OptimizationSummary summary;
  summary.algorithm = options.algorithm;
  summary.termination = TerminationType::kNoFeasiblePoint;
  summary.message = "not started: stopped on request";
  summary.best = FitnessResult::NotEvaluated();
  summary.stopped = true;
  return summary;
}

// Solves every run in `runs`, in parallel where the solver allows it; a run
// not yet started when the problem asks to stop is skipped (NotStarted).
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
    if (subproblem.ShouldStop()) {
      run.summary = NotStarted(sub);
    } else {
      run.summary = Minimize(subproblem, sub);
    }
  }
}

bool AnyStopped(const std::vector<Run>& runs) {
  return std::any_of(runs.begin(), runs.end(), [](const Run& r) { return r.summary.stopped; });
}

// The problem's own evaluation of a run's best point: the eps constraints
// (appended last) removed.
FitnessResult Original(const FitnessResult& best, size_t constraint_count) {
  FitnessResult r = best;
  if (r.ok()) r.constraints.resize(constraint_count);
  return r;
}

// The payoff table's range of each objective over the anchors' best points;
// ok = false when an anchor found no feasible point (or was stopped first).
struct Payoff {
  bool ok = true;
  std::vector<double> low, high;
};

Payoff PayoffTable(const std::vector<Run>& anchors, size_t own_constraints, double tolerance) {
  const size_t m = anchors.size();
  Payoff payoff;
  payoff.low.assign(m, std::numeric_limits<double>::infinity());
  payoff.high.assign(m, -std::numeric_limits<double>::infinity());
  for (const Run& run : anchors) {
    const FitnessResult& best = run.summary.best;
    if (!best.ok() || !Original(best, own_constraints).Feasible(tolerance)) {
      payoff.ok = false;
      continue;
    }
    for (size_t k = 0; k < m; ++k) {
      payoff.low[k] = std::min(payoff.low[k], best.objectives[k]);
      payoff.high[k] = std::max(payoff.high[k], best.objectives[k]);
    }
  }
  return payoff;
}

// The subproblems: minimize objective 1 under one eps level per objective
// 2..m, levels spanning the payoff range, endpoints included.
std::vector<Run> EpsilonGrid(const Payoff& payoff, size_t m, size_t levels) {
  const size_t grid = m == 2 ? levels : levels * levels;
  std::vector<Run> subproblems;
  for (size_t cell = 0; cell < grid; ++cell) {
    Run run;
    run.minimized = 0;
    size_t rest = cell;
    for (size_t k = 1; k < m; ++k) {
      const double t = static_cast<double>(rest % levels) / static_cast<double>(levels - 1);
      rest /= levels;
      const double range = payoff.high[k] - payoff.low[k];
      run.bounds.push_back({k, payoff.low[k] + t * range, range > 0.0 ? range : 1.0});
    }
    subproblems.push_back(std::move(run));
  }
  return subproblems;
}

// The best points that make the front, with the problem's own evaluation.
struct FrontRuns {
  std::vector<std::vector<double>> points;
  std::vector<FitnessResult> results;
  int unattainable = 0;  // subproblems with no feasible point for their eps levels
  int finished = 0;      // runs that ended without a stop request
};

// Gathers the runs' best points and adds their evaluations to *summary; sets
// summary->generations to the subproblems that finished.
FrontRuns CollectFront(const std::vector<Run>& anchors, const std::vector<Run>& subproblems,
                       size_t own_constraints, ParetoSummary* summary) {
  FrontRuns front;
  // A subproblem whose eps box is empty (with 3 objectives many grid cells ask
  // for an unattainable pair of levels) returns its least-violating point,
  // which need not be Pareto-optimal: only subproblems that met their eps
  // constraints contribute. Anchors always do. A run stopped before its first
  // evaluation has no point.
  for (const auto* runs : {&anchors, &subproblems}) {
    for (const Run& run : *runs) {
      summary->evaluations += run.summary.evaluations;
      summary->failed_evaluations += run.summary.failed_evaluations;
      if (!run.summary.stopped) ++front.finished;
      if (runs == &subproblems && !run.summary.stopped) ++summary->generations;
      if (run.summary.best_x.empty() || !run.summary.best.evaluated()) continue;
      if (!run.bounds.empty() && !run.summary.found_feasible) {
        ++front.unattainable;
        continue;
      }
      front.points.push_back(run.summary.best_x);
      front.results.push_back(Original(run.summary.best, own_constraints));
    }
  }
  return front;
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
  Payoff payoff = PayoffTable(anchors, own_constraints, tolerance);

  // 2. The eps grid over objectives 2..m (no grid once a stop request came).
  std::vector<Run> subproblems;
  const bool stopped_in_anchors = AnyStopped(anchors);
  if (payoff.ok && !stopped_in_anchors) {
    subproblems = EpsilonGrid(payoff, m, levels);
    SolveAll(problem, options, budget, static_cast<int>(m), &subproblems);
  }
  const bool stopped = stopped_in_anchors || AnyStopped(subproblems);

  // 3. The front: non-dominated set of every run's best point.
  const FrontRuns runs = CollectFront(anchors, subproblems, own_constraints, &summary);
  summary.SetFront(ParetoFront::FromEvaluations(runs.points, runs.results, tolerance));
  std::ostringstream message;
  if (!summary.front.feasible) {
    summary.termination = ParetoTermination::kNoFeasiblePoint;
    message << "no feasible design found";
    if (stopped) message << " before the stop request";
  } else if (stopped) {
    summary.termination = ParetoTermination::kStopped;
    message << "stopped on request after " << runs.finished << " of " << m + grid << " runs";
  } else {
    summary.termination = ParetoTermination::kCompleted;
    message << m << " anchor runs and " << subproblems.size() << " subproblems ("
            << runs.unattainable << " with no feasible point for their eps levels)";
  }
  if (!payoff.ok && !stopped_in_anchors)
    message << "; an anchor run found no feasible point, so no eps grid was built";
  message << "; " << budget << " evaluations per run";
  summary.message = message.str();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

}  // namespace railopt::optim
