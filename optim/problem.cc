#include <railopt/optim/problem.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace railopt::optim {

double FitnessResult::Violation() const {
  if (!ok()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (double g : constraints) worst = std::max(worst, g);
  for (double h : equalities) worst = std::max(worst, std::fabs(h));
  return worst;
}

EvaluationStatus FitnessResult::RecordedStatus() const {
  return evaluated() ? status : EvaluationStatus::kInfeasibleDesign;
}

Evaluation FitnessResult::ToEvaluation() const {
  if (!ok()) return Evaluation::Failure(RecordedStatus(), reason);
  Evaluation evaluation;
  evaluation.metrics = metrics;
  return evaluation;
}

FitnessResult FitnessResult::Failed(EvaluationStatus status, std::string reason) {
  FitnessResult result;
  result.status = status;
  result.reason = std::move(reason);
  result.objective = std::numeric_limits<double>::quiet_NaN();
  return result;
}

FitnessResult FitnessResult::NotEvaluated() {
  return Failed(EvaluationStatus::kNotEvaluated, "study stopped");
}

std::vector<FitnessResult> Problem::BatchFitness(const std::vector<std::vector<double>>& points,
                                                 const std::function<bool()>& stop) const {
  std::vector<FitnessResult> results;
  results.reserve(points.size());
  for (const auto& x : points) {
    results.push_back(stop() ? FitnessResult::NotEvaluated() : Fitness(x));
  }
  return results;
}

bool Problem::Gradient(const std::vector<double>&, std::vector<double>*,
                       std::vector<std::vector<double>>*) const {
  return false;
}

}  // namespace railopt::optim
