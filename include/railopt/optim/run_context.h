// State of one optimization run (one start): maps the algorithm's unit box to
// the problem's coordinates, counts evaluations against the run's budget, keeps
// the best point, caches the last point (algorithms ask for the objective and
// the constraints of the same point separately) and computes central-difference
// gradients as one batch. It is also where a run meets the stop request: before
// each new point it asks the problem's ShouldStop(), and from the first true on
// it evaluates nothing more (stopped()); the driver then ends its run. Internal
// to optim/.
#pragma once

#include <functional>
#include <vector>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/optimizer.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

// What an algorithm is told about a failed point: far worse than any real
// objective (objectives are weighted sums of metrics of order one) and
// infeasible, so that it steps away.
inline constexpr double kFailedObjective = 1.0e6;
inline constexpr double kFailedConstraint = 1.0e6;

class RunContext {
 public:
  // batch: evaluator for finite-difference stencils; nullptr evaluates them on
  // `instance` in the calling thread.
  RunContext(const Problem& instance, std::vector<double> lower, std::vector<double> upper,
             int budget, const OptimizerOptions& options, const BatchEvaluator* batch);

  // FitnessResult::NotEvaluated() once the run is stopped.
  const FitnessResult& Evaluate(const std::vector<double>& z);
  // Central differences (one-sided at the box faces) of value(F(z)), in z.
  std::vector<double> ObjectiveGradient(const std::vector<double>& z,
                                        const std::function<double(const FitnessResult&)>& value);
  std::vector<std::vector<double>> ConstraintJacobian(const std::vector<double>& z);
  // The problem's exact gradients at z in the unit box (objective, then
  // inequality constraints); false when it has none (or they failed): use the
  // finite-difference functions instead.
  bool ExactGradient(const std::vector<double>& z, std::vector<double>* objective,
                     std::vector<std::vector<double>>* constraints);
  std::vector<std::vector<double>> EqualityJacobian(const std::vector<double>& z);

  bool BudgetExhausted() const { return evaluations_ >= budget_; }
  // Asks the problem's stop request (unless already stopped); true from then on.
  bool StopRequested();
  // True once a stop request has been seen: a point was skipped, or will be.
  bool stopped() const { return stopped_; }
  int evaluations() const { return evaluations_; }
  int failed_evaluations() const { return failed_; }
  // The best evaluated point; FitnessResult::NotEvaluated() and an empty best_z
  // when the run was stopped before its first evaluation.
  const FitnessResult& best() const { return best_; }
  const std::vector<double>& best_z() const { return best_z_; }
  std::vector<double> ToProblem(const std::vector<double>& z) const;

 private:
  void Record(const std::vector<double>& z, const FitnessResult& result);
  void Stencil(const std::vector<double>& z);
  std::vector<std::vector<double>> Jacobian(
      const std::vector<double>& z, size_t rows,
      const std::function<double(const FitnessResult&, size_t)>& entry);

  const Problem& instance_;
  std::vector<double> lower_, upper_;
  int budget_;
  const OptimizerOptions& options_;
  const BatchEvaluator* batch_;
  int evaluations_ = 0;
  int failed_ = 0;
  bool stopped_ = false;
  FitnessResult best_;
  std::vector<double> best_z_;
  std::vector<double> last_z_;
  FitnessResult last_;
  // Finite-difference stencil at stencil_z_: for variable j, points z -/+ h e_j.
  std::vector<double> stencil_z_;
  std::vector<FitnessResult> stencil_minus_, stencil_plus_;
  std::vector<double> stencil_h_minus_, stencil_h_plus_;
  // Exact gradient cache at exact_z_.
  std::vector<double> exact_z_;
  bool exact_ok_ = false;
  std::vector<double> exact_objective_;
  std::vector<std::vector<double>> exact_constraints_;
};

}  // namespace railopt::optim
