// The optimizer layer's view of a design problem (pagmo2's shape): any type with
// a fitness and bounds. Minimize objective(x) subject to constraints(x) <= 0 and
// lower <= x <= upper. A failed evaluation (unstable design, integrator failure,
// NaN) is a FitnessResult with a failure status and its reason: drivers treat it
// as an infeasible point, never as a crash.
//
// Stopping: every driver (Minimize's NLopt and Ipopt runs, the batch evaluator,
// NSGA-II, the epsilon-constraint method) asks Problem::ShouldStop() before it
// evaluates a point and between its iterations or generations. Once it says
// true the driver evaluates nothing more and ends with a "stopped" termination
// and the best of what it did evaluate; a point it skipped is reported as
// FitnessResult::NotEvaluated(), never as a failed design.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <railopt/model/model.h>

namespace railopt::optim {

struct FitnessResult {
  // The outcome: kOk; a failure (unstable design, integrator failure, ...) with
  // its reason; or kNotEvaluated, a point skipped because the run was stopped,
  // which drivers neither count nor keep (ok() is false, so that code unaware
  // of stops sees an unusable point).
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;               // why the evaluation failed
  double objective = 0.0;           // to minimize (single-objective problems)
  std::vector<double> objectives;   // to minimize together (objective_count() >= 2)
  std::vector<double> constraints;  // feasible when every entry <= 0
  std::vector<double> equalities;   // feasible when every entry == 0 (within tolerance)
  Metrics metrics;                  // everything the model reported (model problems)
  // When the evaluation ran elsewhere (a distributed study's worker): its wall
  // time there and the worker's rank; -1: in the calling thread, which measures.
  double wall_time_s = -1.0;
  int worker = -1;

  bool ok() const { return status == EvaluationStatus::kOk; }
  bool evaluated() const { return status != EvaluationStatus::kNotEvaluated; }
  // Largest positive constraint value or |equality| (0 when feasible); +inf for
  // a failed point.
  double Violation() const;
  bool Feasible(double tolerance = 1e-9) const { return ok() && Violation() <= tolerance; }
  // The status a case records. A skipped point is recorded as stopped studies
  // have always recorded it: an infeasible design, with the reason "study
  // stopped" (the recorded outputs keep their shape).
  EvaluationStatus RecordedStatus() const;
  // The evaluation a case records: the metrics, or the failure (RecordedStatus).
  Evaluation ToEvaluation() const;
  static FitnessResult Failed(EvaluationStatus status, std::string reason);
  // A point not evaluated because the run was stopped (kNotEvaluated, "study
  // stopped").
  static FitnessResult NotEvaluated();
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::string name() const = 0;
  virtual size_t dimension() const = 0;
  virtual std::vector<double> lower_bounds() const = 0;
  virtual std::vector<double> upper_bounds() const = 0;
  // 1: Fitness sets `objective`; >= 2: it sets `objectives` (multi-objective).
  virtual size_t objective_count() const { return 1; }
  virtual size_t constraint_count() const { return 0; }           // g(x) <= 0
  virtual size_t equality_constraint_count() const { return 0; }  // h(x) == 0
  virtual FitnessResult Fitness(const std::vector<double>& x) const = 0;

  // Exact gradients where the problem has them (objective, then one row per
  // constraint). Default: none; drivers then use finite differences.
  virtual bool has_gradient() const { return false; }
  virtual bool Gradient(const std::vector<double>& x, std::vector<double>* objective_gradient,
                        std::vector<std::vector<double>>* constraint_jacobian) const;

  // kConstant: Fitness may run concurrently on one instance; kBasic: the batch
  // evaluator clones one instance per thread; kNone: evaluated on one thread only.
  virtual ThreadSafety thread_safety() const = 0;
  virtual std::unique_ptr<Problem> Clone() const = 0;

  // The stop request every driver polls (see the top of this file): true once
  // the run must end (a signal, a wall-time budget). Once true it should stay
  // true. Called often and from any thread, so it must be cheap and thread-safe.
  // A decorator forwards it to the problem it wraps. Default: never.
  virtual bool ShouldStop() const { return false; }

  // Optional capability (pagmo2's batch_fitness): a problem that evaluates
  // many points at once better than one call per point (its evaluations run
  // in other processes, include/railopt/runner/cluster/cluster.h). BatchEvaluator then hands it
  // whole batches instead of running its own threads. Results are in input order; once `stop`
  // returns true, points not yet started are FitnessResult::NotEvaluated(). Must be thread-safe
  // when has_batch_fitness().
  virtual bool has_batch_fitness() const { return false; }
  virtual std::vector<FitnessResult> BatchFitness(const std::vector<std::vector<double>>& points,
                                                  const std::function<bool()>& stop) const;
};

// A problem that forwards everything to another: the base of decorators (the
// recorder's, the multi-fidelity correction's), which override what they
// change.
class ForwardingProblem : public Problem {
 public:
  explicit ForwardingProblem(std::unique_ptr<Problem> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return inner_->name(); }
  size_t dimension() const override { return inner_->dimension(); }
  std::vector<double> lower_bounds() const override { return inner_->lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_->upper_bounds(); }
  size_t objective_count() const override { return inner_->objective_count(); }
  size_t constraint_count() const override { return inner_->constraint_count(); }
  size_t equality_constraint_count() const override { return inner_->equality_constraint_count(); }
  FitnessResult Fitness(const std::vector<double>& x) const override { return inner_->Fitness(x); }
  ThreadSafety thread_safety() const override { return inner_->thread_safety(); }
  bool ShouldStop() const override { return inner_->ShouldStop(); }
  bool has_batch_fitness() const override { return inner_->has_batch_fitness(); }
  std::vector<FitnessResult> BatchFitness(const std::vector<std::vector<double>>& points,
                                          const std::function<bool()>& stop) const override {
    return inner_->BatchFitness(points, stop);
  }

 protected:
  const Problem& inner() const { return *inner_; }

 private:
  std::unique_ptr<Problem> inner_;
};

}  // namespace railopt::optim
