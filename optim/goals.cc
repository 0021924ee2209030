#include <railopt/optim/goals.h>

#include <cmath>

namespace railopt::optim {

double MetricConstraint::Value(double metric_value) const {
  const double norm = bound == 0.0 ? 1.0 : std::fabs(bound);
  return sense == Sense::kMax ? (metric_value - bound) / norm : (bound - metric_value) / norm;
}

void Goals::Check(const std::function<void(const std::string& metric, const SourceLocation& where)>&
                      require_metric) const {
  for (const auto& term : objective) {
    require_metric(term.metric, term.where);
    if (!(term.scale > 0.0) || !std::isfinite(term.scale)) {
      throw UserError(term.where, "scale", "objective scale must be > 0");
    }
    if (!std::isfinite(term.weight)) throw UserError(term.where, "weight", "weight must be finite");
  }
  for (const auto& c : constraints) require_metric(c.metric, c.where);
}

void Goals::Score(const Metrics& metrics, FitnessResult* result) const {
  if (objective_metrics.empty()) {
    result->objective = 0.0;
    for (const auto& term : objective) {
      result->objective += term.weight * metrics.Get(term.metric) / term.scale;
    }
  } else {
    result->objectives.clear();
    for (const auto& metric : objective_metrics) result->objectives.push_back(metrics.Get(metric));
    result->objective = result->objectives.front();
  }
  result->constraints.clear();
  for (const auto& c : constraints) result->constraints.push_back(c.Value(metrics.Get(c.metric)));
}

std::string Goals::FirstAbsentMetric(const Metrics& metrics) const {
  auto absent = [&metrics](const std::string& metric) {
    const double* value = metrics.Find(metric);
    return value != nullptr && Metrics::IsAbsent(*value);
  };
  for (const auto& term : objective) {
    if (absent(term.metric)) return term.metric;
  }
  for (const auto& metric : objective_metrics) {
    if (absent(metric)) return metric;
  }
  for (const auto& c : constraints) {
    if (absent(c.metric)) return c.metric;
  }
  return "";
}

FitnessResult Goals::AbsentGoal(const std::string& metric) {
  return FitnessResult::Failed(EvaluationStatus::kInfeasibleDesign,
                               "metric " + metric + " of the goals is not computed at this design");
}

void CheckObjectiveMetrics(const std::vector<std::string>& metrics, const SourceLocation& where) {
  if (metrics.size() < 2 || metrics.size() > 3) {
    throw UserError(where, "objectives.metrics", "give 2 or 3 metrics to minimize together");
  }
  for (size_t i = 0; i < metrics.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (metrics[i] == metrics[j]) {
        throw UserError(where, "objectives.metrics", "metric '" + metrics[i] + "' twice");
      }
    }
  }
}

}  // namespace railopt::optim
