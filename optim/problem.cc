#include <railopt/optim/problem.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace railopt::optim {

double FitnessResult::Violation() const {
  if (!ok) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (double g : constraints) worst = std::max(worst, g);
  for (double h : equalities) worst = std::max(worst, std::fabs(h));
  return worst;
}

FitnessResult FitnessResult::Failed(EvaluationStatus status, std::string reason) {
  FitnessResult result;
  result.ok = false;
  result.status = status;
  result.reason = std::move(reason);
  result.objective = std::numeric_limits<double>::quiet_NaN();
  return result;
}

FitnessResult FitnessResult::NotEvaluated() {
  FitnessResult result = Failed(EvaluationStatus::kInfeasibleDesign, "study stopped");
  result.evaluated = false;
  return result;
}

bool Problem::Gradient(const std::vector<double>&, std::vector<double>*,
                       std::vector<std::vector<double>>*) const {
  return false;
}

}  // namespace railopt::optim
