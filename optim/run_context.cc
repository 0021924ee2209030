#include <railopt/optim/run_context.h>

#include <algorithm>
#include <cmath>

namespace railopt::optim {

RunContext::RunContext(const Problem& instance, std::vector<double> lower,
                       std::vector<double> upper, int budget, const OptimizerOptions& options,
                       const BatchEvaluator* batch)
    : instance_(instance),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      budget_(budget),
      options_(options),
      batch_(batch) {
  best_ = FitnessResult::NotEvaluated();
}

bool RunContext::StopRequested() {
  if (!stopped_ && instance_.ShouldStop()) stopped_ = true;
  return stopped_;
}

std::vector<double> RunContext::ToProblem(const std::vector<double>& z) const {
  std::vector<double> x(z.size());
  for (size_t i = 0; i < z.size(); ++i) {
    x[i] = lower_[i] + std::clamp(z[i], 0.0, 1.0) * (upper_[i] - lower_[i]);
  }
  return x;
}

void RunContext::Record(const std::vector<double>& z, const FitnessResult& result) {
  if (!result.evaluated()) {
    stopped_ = true;  // skipped by the batch evaluator on the stop request
    return;
  }
  ++evaluations_;
  if (!result.ok()) ++failed_;
  if (best_z_.empty() || Better(result, best_, options_.constraint_tolerance)) {
    best_ = result;
    best_z_ = z;
  }
}

const FitnessResult& RunContext::Evaluate(const std::vector<double>& z) {
  if (z == last_z_) return last_;
  last_ = StopRequested() ? FitnessResult::NotEvaluated() : instance_.Fitness(ToProblem(z));
  last_z_ = z;
  Record(z, last_);
  return last_;
}

void RunContext::Stencil(const std::vector<double>& z) {
  if (z == stencil_z_) return;
  const size_t n = z.size();
  const double h = options_.finite_difference_step;
  std::vector<std::vector<double>> points;
  stencil_h_minus_.assign(n, 0.0);
  stencil_h_plus_.assign(n, 0.0);
  for (size_t j = 0; j < n; ++j) {
    // Stay inside the box: one-sided where a face is closer than h.
    stencil_h_minus_[j] = std::min(h, z[j]);
    stencil_h_plus_[j] = std::min(h, 1.0 - z[j]);
    auto minus = z, plus = z;
    minus[j] -= stencil_h_minus_[j];
    plus[j] += stencil_h_plus_[j];
    points.push_back(ToProblem(minus));
    points.push_back(ToProblem(plus));
  }
  std::vector<FitnessResult> results;
  if (batch_ != nullptr) {
    results = batch_->Evaluate(points);
  } else {
    for (const auto& p : points) {
      results.push_back(StopRequested() ? FitnessResult::NotEvaluated() : instance_.Fitness(p));
    }
  }
  stencil_minus_.clear();
  stencil_plus_.clear();
  for (size_t j = 0; j < n; ++j) {
    stencil_minus_.push_back(results[2 * j]);
    stencil_plus_.push_back(results[2 * j + 1]);
    auto minus = z, plus = z;
    minus[j] -= stencil_h_minus_[j];
    plus[j] += stencil_h_plus_[j];
    Record(minus, results[2 * j]);
    Record(plus, results[2 * j + 1]);
  }
  // A stencil cut short by a stop request is not kept for reuse.
  stencil_z_ = BatchEvaluator::AnySkipped(results) ? std::vector<double>{} : z;
}

std::vector<double> RunContext::ObjectiveGradient(
    const std::vector<double>& z, const std::function<double(const FitnessResult&)>& value) {
  Stencil(z);
  const FitnessResult& center = Evaluate(z);
  std::vector<double> gradient(z.size(), 0.0);
  for (size_t j = 0; j < z.size(); ++j) {
    const double hm = stencil_h_minus_[j], hp = stencil_h_plus_[j];
    const double fm = hm > 0.0 ? value(stencil_minus_[j]) : value(center);
    const double fp = hp > 0.0 ? value(stencil_plus_[j]) : value(center);
    gradient[j] = (fp - fm) / (hm + hp);
  }
  return gradient;
}

std::vector<std::vector<double>> RunContext::Jacobian(
    const std::vector<double>& z, size_t rows,
    const std::function<double(const FitnessResult&, size_t)>& entry) {
  Stencil(z);
  const FitnessResult& center = Evaluate(z);
  std::vector<std::vector<double>> jacobian(rows, std::vector<double>(z.size(), 0.0));
  for (size_t i = 0; i < rows; ++i) {
    for (size_t j = 0; j < z.size(); ++j) {
      const double hm = stencil_h_minus_[j], hp = stencil_h_plus_[j];
      const double gm = hm > 0.0 ? entry(stencil_minus_[j], i) : entry(center, i);
      const double gp = hp > 0.0 ? entry(stencil_plus_[j], i) : entry(center, i);
      jacobian[i][j] = (gp - gm) / (hm + hp);
    }
  }
  return jacobian;
}

bool RunContext::ExactGradient(const std::vector<double>& z, std::vector<double>* objective,
                               std::vector<std::vector<double>>* constraints) {
  if (!instance_.has_gradient() || instance_.equality_constraint_count() > 0) return false;
  if (z != exact_z_) {
    if (StopRequested()) return false;
    exact_z_ = z;
    std::vector<double> gx;
    std::vector<std::vector<double>> jx;
    exact_ok_ = instance_.Gradient(ToProblem(z), &gx, &jx);
    ++evaluations_;  // a gradient costs about one evaluation of the model
    if (exact_ok_) {
      // Chain rule through x = lower + z (upper - lower).
      exact_objective_.assign(z.size(), 0.0);
      for (size_t j = 0; j < z.size(); ++j) exact_objective_[j] = gx[j] * (upper_[j] - lower_[j]);
      exact_constraints_ = jx;
      for (auto& row : exact_constraints_) {
        for (size_t j = 0; j < z.size(); ++j) row[j] *= upper_[j] - lower_[j];
      }
    }
  }
  if (!exact_ok_) return false;
  if (objective) *objective = exact_objective_;
  if (constraints) *constraints = exact_constraints_;
  return true;
}

std::vector<std::vector<double>> RunContext::ConstraintJacobian(const std::vector<double>& z) {
  std::vector<std::vector<double>> exact;
  if (ExactGradient(z, nullptr, &exact)) return exact;
  return Jacobian(z, instance_.constraint_count(), [](const FitnessResult& r, size_t i) {
    return r.ok() ? r.constraints[i] : kFailedConstraint;
  });
}

std::vector<std::vector<double>> RunContext::EqualityJacobian(const std::vector<double>& z) {
  return Jacobian(z, instance_.equality_constraint_count(), [](const FitnessResult& r, size_t i) {
    return r.ok() ? r.equalities[i] : kFailedConstraint;
  });
}

}  // namespace railopt::optim
