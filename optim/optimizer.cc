#include <railopt/optim/optimizer.h>

#include <omp.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "ipopt_run.h"
#include <railopt/core/enum_names.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/design_space.h>
#include <railopt/optim/run_context.h>

namespace railopt::optim {
namespace {

struct NloptRun {
  RunContext* context;
  // The algorithm lacks support for inequality / equality constraints: they
  // enter the objective as a quadratic penalty instead.
  bool penalize_inequalities;
  bool penalize_equalities;
  double penalty;
};

// NLopt's way to end a run from a callback: throwing nlopt::forced_stop makes
// it force-stop the algorithm (nlopt_force_stop) and rethrow from optimize().
// The run is stopped before the point's value is used: the point was skipped.
void StopIfRequested(RunContext& context) {
  if (context.stopped()) throw nlopt::forced_stop();
}

// After a callback's evaluations (the point, its gradient stencil): the budget
// is spent, or a stop request cut the stencil short.
void EndIfSpent(RunContext& context) {
  if (context.BudgetExhausted() || context.stopped()) throw nlopt::forced_stop();
}

double NloptObjective(unsigned n, const double* z, double* gradient, void* data) {
  auto* run = static_cast<NloptRun*>(data);
  std::vector<double> point(z, z + n);
  const FitnessResult& f = run->context->Evaluate(point);
  StopIfRequested(*run->context);
  auto value = [run](const FitnessResult& r) {
    if (!r.ok()) return kFailedObjective;
    double v = r.objective;
    if (run->penalize_inequalities) {
      for (double g : r.constraints) v += run->penalty * std::pow(std::max(0.0, g), 2);
    }
    if (run->penalize_equalities) {
      for (double h : r.equalities) v += run->penalty * h * h;
    }
    return v;
  };
  const double here = value(f);
  if (gradient != nullptr) {
    std::vector<double> df;
    std::vector<std::vector<double>> dg;
    if (f.ok() && !run->penalize_equalities && run->context->ExactGradient(point, &df, &dg)) {
      // Exact gradient of the objective plus, where the algorithm needs it, of
      // the quadratic penalty 2 rho max(0, g) dg.
      if (run->penalize_inequalities) {
        for (size_t i = 0; i < f.constraints.size(); ++i) {
          const double active = std::max(0.0, f.constraints[i]);
          for (size_t j = 0; j < df.size(); ++j) df[j] += 2.0 * run->penalty * active * dg[i][j];
        }
      }
      std::copy(df.begin(), df.end(), gradient);
    } else {
      const auto grad = run->context->ObjectiveGradient(point, value);
      std::copy(grad.begin(), grad.end(), gradient);
    }
  }
  EndIfSpent(*run->context);
  return here;
}

void NloptConstraints(unsigned m, double* result, unsigned n, const double* z, double* gradient,
                      void* data) {
  auto* run = static_cast<NloptRun*>(data);
  std::vector<double> point(z, z + n);
  const FitnessResult& f = run->context->Evaluate(point);
  StopIfRequested(*run->context);
  for (unsigned i = 0; i < m; ++i) result[i] = f.ok() ? f.constraints[i] : kFailedConstraint;
  if (gradient != nullptr) {
    const auto jacobian = run->context->ConstraintJacobian(point);
    for (unsigned i = 0; i < m; ++i) {
      for (unsigned j = 0; j < n; ++j) gradient[i * n + j] = jacobian[i][j];
    }
  }
  EndIfSpent(*run->context);
}

void NloptEqualities(unsigned m, double* result, unsigned n, const double* z, double* gradient,
                     void* data) {
  auto* run = static_cast<NloptRun*>(data);
  std::vector<double> point(z, z + n);
  const FitnessResult& f = run->context->Evaluate(point);
  StopIfRequested(*run->context);
  for (unsigned i = 0; i < m; ++i) result[i] = f.ok() ? f.equalities[i] : kFailedConstraint;
  if (gradient != nullptr) {
    const auto jacobian = run->context->EqualityJacobian(point);
    for (unsigned i = 0; i < m; ++i) {
      for (unsigned j = 0; j < n; ++j) gradient[i * n + j] = jacobian[i][j];
    }
  }
  EndIfSpent(*run->context);
}

RunTermination NloptTermination(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS:
      return RunTermination::kSuccess;
    case nlopt::STOPVAL_REACHED:
      return RunTermination::kStopvalReached;
    case nlopt::FTOL_REACHED:
      return RunTermination::kFtolReached;
    case nlopt::XTOL_REACHED:
      return RunTermination::kXtolReached;
    case nlopt::MAXEVAL_REACHED:
      return RunTermination::kMaxevalReached;
    case nlopt::MAXTIME_REACHED:
      return RunTermination::kMaxtimeReached;
    case nlopt::FAILURE:
      return RunTermination::kFailure;
    case nlopt::INVALID_ARGS:
      return RunTermination::kInvalidArgs;
    case nlopt::OUT_OF_MEMORY:
      return RunTermination::kOutOfMemory;
    case nlopt::ROUNDOFF_LIMITED:
      return RunTermination::kRoundoffLimited;
    case nlopt::FORCED_STOP:
      return RunTermination::kBudgetExhausted;
    default:
      return RunTermination::kUnknown;
  }
}

bool NeedsLocalOptimizer(nlopt::algorithm a) {
  return a == nlopt::G_MLSL || a == nlopt::G_MLSL_LDS || a == nlopt::GN_MLSL ||
         a == nlopt::GD_MLSL || a == nlopt::GN_MLSL_LDS || a == nlopt::GD_MLSL_LDS ||
         a == nlopt::AUGLAG || a == nlopt::AUGLAG_EQ || a == nlopt::LD_AUGLAG ||
         a == nlopt::LN_AUGLAG || a == nlopt::LD_AUGLAG_EQ || a == nlopt::LN_AUGLAG_EQ;
}

StartSummary RunNlopt(nlopt::algorithm algorithm, const Problem& instance,
                      const std::vector<double>& lower, const std::vector<double>& upper,
                      const std::vector<double>& z0, int budget, const OptimizerOptions& options,
                      int start_index, const BatchEvaluator* batch) {
  const size_t n = z0.size();
  RunContext context(instance, lower, upper, budget, options, batch);
  // Stochastic NLopt algorithms draw from NLopt's (thread-local) generator:
  // seeding it per run makes the run independent of which thread executes it.
  nlopt::srand(options.seed * 1000003ULL + static_cast<unsigned long>(start_index));
  nlopt::opt opt(algorithm, static_cast<unsigned>(n));
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_xtol_rel(options.xtol_rel);
  opt.set_ftol_rel(options.ftol_rel);
  opt.set_maxeval(budget + 1);
  if (NeedsLocalOptimizer(algorithm)) {
    const bool derivative = algorithm == nlopt::GD_MLSL || algorithm == nlopt::GD_MLSL_LDS ||
                            algorithm == nlopt::LD_AUGLAG || algorithm == nlopt::LD_AUGLAG_EQ;
    nlopt::opt local(derivative ? nlopt::LD_LBFGS : nlopt::LN_BOBYQA, static_cast<unsigned>(n));
    local.set_xtol_rel(options.xtol_rel * 100.0);
    local.set_ftol_rel(options.ftol_rel * 100.0);
    local.set_maxeval(std::max(50, budget / 20));
    opt.set_local_optimizer(local);
  }
  NloptRun run{&context, false, false, options.penalty};
  opt.set_min_objective(NloptObjective, &run);
  const size_t m = instance.constraint_count();
  if (m > 0) {
    try {
      opt.add_inequality_mconstraint(NloptConstraints, &run,
                                     std::vector<double>(m, options.constraint_tolerance * 0.1));
    } catch (const std::invalid_argument&) {
      run.penalize_inequalities = true;
    }
  }
  const size_t meq = instance.equality_constraint_count();
  if (meq > 0) {
    try {
      opt.add_equality_mconstraint(NloptEqualities, &run,
                                   std::vector<double>(meq, options.constraint_tolerance * 0.1));
    } catch (const std::invalid_argument&) {
      run.penalize_equalities = true;
    }
  }
  std::vector<double> z = z0;
  double value = 0.0;
  StartSummary summary;
  summary.index = start_index;
  try {
    summary.termination = NloptTermination(opt.optimize(z, value));
  } catch (const nlopt::forced_stop&) {
    summary.termination =
        context.stopped() ? RunTermination::kStopped : RunTermination::kBudgetExhausted;
  } catch (const nlopt::roundoff_limited&) {
    summary.termination = RunTermination::kRoundoffLimited;
  } catch (const std::runtime_error& error) {
    summary.termination = RunTermination::kFailure;
    summary.failure = error.what();
  }
  summary.initial_x = context.ToProblem(z0);
  // Stopped before its first evaluation: the start point, not evaluated.
  summary.best_x = context.ToProblem(context.best_z().empty() ? z0 : context.best_z());
  summary.best = context.best();
  summary.evaluations = context.evaluations();
  summary.failed_evaluations = context.failed_evaluations();
  return summary;
}

constexpr EnumName<TerminationType> kTerminationTypeNames[] = {
    {TerminationType::kConverged, "converged"},
    {TerminationType::kBudgetExhausted, "budget-exhausted"},
    {TerminationType::kNoFeasiblePoint, "no-feasible-point"},
    {TerminationType::kFailure, "failure"},
    {TerminationType::kStopped, "stopped"}};

constexpr EnumName<RunTermination> kRunTerminationNames[] = {
    {RunTermination::kSuccess, "success"},
    {RunTermination::kStopvalReached, "stopval-reached"},
    {RunTermination::kFtolReached, "ftol-reached"},
    {RunTermination::kXtolReached, "xtol-reached"},
    {RunTermination::kMaxevalReached, "maxeval-reached"},
    {RunTermination::kMaxtimeReached, "maxtime-reached"},
    {RunTermination::kBudgetExhausted, "budget-exhausted"},
    {RunTermination::kStopped, "stopped"},
    {RunTermination::kRoundoffLimited, "roundoff-limited"},
    {RunTermination::kInfeasibleProblem, "infeasible-problem"},
    {RunTermination::kRestorationFailed, "restoration-failed"},
    {RunTermination::kStepComputationError, "step-computation-error"},
    {RunTermination::kInvalidNumber, "invalid-number"},
    {RunTermination::kInvalidArgs, "invalid-args"},
    {RunTermination::kOutOfMemory, "out-of-memory"},
    {RunTermination::kInitializationFailed, "ipopt-initialization-failed"},
    {RunTermination::kFailure, "failure"},
    {RunTermination::kUnknown, "unknown"}};

}  // namespace

const char* ToString(TerminationType type) { return EnumToName(kTerminationTypeNames, type); }

const char* ToString(RunTermination termination) {
  return EnumToName(kRunTerminationNames, termination);
}

bool Converged(RunTermination termination) {
  return termination == RunTermination::kSuccess || termination == RunTermination::kFtolReached ||
         termination == RunTermination::kXtolReached ||
         termination == RunTermination::kStopvalReached;
}

std::string StartSummary::TerminationText() const {
  return failure.empty() ? ToString(termination) : ToString(termination) + (": " + failure);
}

bool OptimizerOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (algorithm != "ipopt" && algorithm.rfind("nlopt:", 0) != 0) {
    return fail("algorithm must be \"nlopt:<NAME>\" or \"ipopt\", got \"" + algorithm + "\"");
  }
  if (algorithm != "ipopt" && nlopt_algorithm_from_string(algorithm.substr(6).c_str()) < 0) {
    return fail("unknown NLopt algorithm \"" + algorithm.substr(6) + "\"");
  }
  if (starts < 1) return fail("starts must be >= 1");
  if (max_evaluations < starts) return fail("max_evaluations must be >= starts");
  if (!(xtol_rel > 0.0) || !(ftol_rel > 0.0)) return fail("tolerances must be > 0");
  if (!(constraint_tolerance >= 0.0)) return fail("constraint_tolerance must be >= 0");
  if (!(finite_difference_step > 0.0 && finite_difference_step < 0.1)) {
    return fail("finite_difference_step must be in (0, 0.1)");
  }
  if (!(penalty > 0.0)) return fail("penalty must be > 0");
  return true;
}

bool Better(const FitnessResult& a, const FitnessResult& b, double tolerance) {
  const bool fa = a.Feasible(tolerance), fb = b.Feasible(tolerance);
  if (fa != fb) return fa;
  if (fa) return a.objective < b.objective;
  if (a.ok() != b.ok()) return a.ok();
  if (a.evaluated() != b.evaluated()) return a.evaluated();  // a failure beats a skipped point
  return a.Violation() < b.Violation();
}

OptimizationSummary Minimize(const Problem& problem, const OptimizerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw UserError(SourceLocation{}, "optimizer", error);
  const auto start_time = std::chrono::steady_clock::now();
  const size_t n = problem.dimension();
  const auto lower = problem.lower_bounds();
  const auto upper = problem.upper_bounds();
  RAILOPT_CHECK(lower.size() == n && upper.size() == n, "bounds of the wrong size");
  const auto initial = UniformSamples(static_cast<size_t>(options.starts), n, options.seed);
  const int budget = options.max_evaluations / options.starts;

  BatchEvaluator evaluator(problem, options.threads);
  OptimizationSummary summary;
  summary.algorithm = options.algorithm;
  summary.starts.resize(initial.size());
  const bool ipopt = options.algorithm == "ipopt";
  const auto algorithm = ipopt ? nlopt::LN_COBYLA
                               : static_cast<nlopt::algorithm>(nlopt_algorithm_from_string(
                                     options.algorithm.substr(6).c_str()));
  const int starts = options.starts;
  // Ipopt runs one start at a time (its MUMPS linear solver is not thread-safe);
  // its finite-difference batches still use every thread.
  const int threads = ipopt ? 1 : std::min(evaluator.threads(), starts);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int s = 0; s < starts; ++s) {
    // One run per thread at a time, each on its thread's problem instance; inside
    // it the finite-difference batches run on that thread (no nested teams).
    const Problem& instance = evaluator.ForThread(threads > 1 ? omp_get_thread_num() : 0);
    const auto& z0 = initial[static_cast<size_t>(s)];
    summary.starts[static_cast<size_t>(s)] =
        ipopt ? RunIpopt(instance, lower, upper, z0, budget, options, s, &evaluator)
              : RunNlopt(algorithm, instance, lower, upper, z0, budget, options, s, &evaluator);
  }
  // Pick the best run in start order: deterministic whatever the thread count.
  bool any_converged = false;
  for (const auto& run : summary.starts) {
    summary.evaluations += run.evaluations;
    summary.failed_evaluations += run.failed_evaluations;
    any_converged = any_converged || Converged(run.termination);
    summary.stopped = summary.stopped || run.termination == RunTermination::kStopped;
    if (summary.best_x.empty() || Better(run.best, summary.best, options.constraint_tolerance)) {
      summary.best = run.best;
      summary.best_x = run.best_x;
    }
  }
  summary.found_feasible = summary.best.Feasible(options.constraint_tolerance);
  if (!summary.found_feasible) {
    summary.termination = TerminationType::kNoFeasiblePoint;
    summary.message = summary.best.ok() ? "best point violates a constraint"
                      : summary.evaluations == 0
                          ? "stopped on request before the first evaluation"
                          : "every evaluation failed: " + summary.best.reason;
  } else if (summary.stopped) {
    summary.termination = TerminationType::kStopped;
    summary.message = "stopped on request; best point of the evaluations made so far";
  } else if (any_converged) {
    summary.termination = TerminationType::kConverged;
    summary.message = "a run met its tolerances";
  } else {
    summary.termination = TerminationType::kBudgetExhausted;
    summary.message = "evaluation budget exhausted before the tolerances were met";
  }
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

std::string OptimizationSummary::BriefReport() const {
  std::ostringstream out;
  out << algorithm << ": " << ToString(termination) << " after " << evaluations << " evaluations ("
      << failed_evaluations << " failed) in " << wall_time_s << " s";
  if (best.ok()) out << "; best objective " << best.objective << ", violation " << best.Violation();
  return out.str();
}

std::string OptimizationSummary::FullReport() const {
  std::ostringstream out;
  out << BriefReport() << "\n" << message << "\n";
  for (const auto& run : starts) {
    out << "  start " << run.index << ": " << run.TerminationText() << ", " << run.evaluations
        << " evaluations, objective "
        << (run.best.ok() ? run.best.objective : std::numeric_limits<double>::quiet_NaN())
        << ", x =";
    for (double x : run.best_x) out << " " << x;
    out << "\n";
  }
  return out.str();
}

}  // namespace railopt::optim
