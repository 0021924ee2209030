#include <railopt/optim/corrected_problem.h>

#include <cmath>

#include <railopt/core/error.h>

namespace railopt::optim {

std::string CorrectedMetricName(const std::string& metric) { return metric + ".corrected"; }

CorrectedProblem::CorrectedProblem(std::unique_ptr<Problem> wrapped,
                                   std::vector<std::string> objective_metrics,
                                   std::vector<MetricConstraint> constraints,
                                   std::vector<MetricCorrection> corrections)
    : ForwardingProblem(std::move(wrapped)),
      objective_metrics_(std::move(objective_metrics)),
      constraints_(std::move(constraints)),
      corrections_(std::move(corrections)) {
  RAILOPT_CHECK(
      objective_metrics_.size() >= 2 && objective_metrics_.size() == inner().objective_count(),
      "one objective metric per objective of a multi-objective inner problem");
  RAILOPT_CHECK(constraints_.size() == inner().constraint_count(),
                "the inner problem's constraints");
}

void CorrectedProblem::Correct(const std::vector<double>& u, FitnessResult* r) const {
  if (!r->ok()) return;
  for (const auto& c : corrections_) {
    const double* value = r->metrics.Find(c.metric);
    if (value == nullptr) continue;
    const double corrected = *value * std::exp(c.log_ratio(u));
    r->metrics.Add(CorrectedMetricName(c.metric), corrected);
    for (size_t k = 0; k < objective_metrics_.size(); ++k) {
      if (objective_metrics_[k] != c.metric) continue;
      if (r->objectives.size() == objective_metrics_.size()) r->objectives[k] = corrected;
    }
    for (size_t j = 0; j < constraints_.size() && j < r->constraints.size(); ++j) {
      if (constraints_[j].metric == c.metric) r->constraints[j] = constraints_[j].Value(corrected);
    }
  }
}

FitnessResult CorrectedProblem::Fitness(const std::vector<double>& u) const {
  FitnessResult r = inner().Fitness(u);
  Correct(u, &r);
  return r;
}

std::vector<FitnessResult> CorrectedProblem::BatchFitness(
    const std::vector<std::vector<double>>& points, const std::function<bool()>& stop) const {
  std::vector<FitnessResult> results = inner().BatchFitness(points, stop);
  for (size_t i = 0; i < results.size(); ++i) Correct(points[i], &results[i]);
  return results;
}

std::unique_ptr<Problem> CorrectedProblem::Clone() const {
  return std::make_unique<CorrectedProblem>(inner().Clone(), objective_metrics_, constraints_,
                                            corrections_);
}

}  // namespace railopt::optim
