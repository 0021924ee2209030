// The goals of a design problem over named metrics: a weighted objective, or
// 2-3 metrics minimized together, and bounds on metrics. A model problem
// (include/railopt/optim/model_problem.h) scores its model's metrics with them; a problem over
// operating scenarios (include/railopt/optim/scenario_problem.h) scores the metrics it
// aggregates over the scenarios.
//
//   objective = sum_i weight_i * metric_i / scale_i
//   constraint (max) g = (metric - max) / |max|,  (min) g = (min - metric) / |min|
//   (divided by 1 instead when the bound is 0), feasible when g <= 0.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/model/model.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

struct ObjectiveTerm {
  std::string metric;
  double weight = 1.0;
  double scale = 1.0;  // > 0: brings the term to order one
  SourceLocation where;
};

struct MetricConstraint {
  std::string metric;
  enum class Sense { kMax, kMin } sense = Sense::kMax;
  double bound = 0.0;
  SourceLocation where;
  double Value(double metric_value) const;
};

struct Goals {
  std::vector<ObjectiveTerm> objective;        // the weighted sum
  std::vector<MetricConstraint> constraints;   // g <= 0
  std::vector<std::string> objective_metrics;  // minimized together (multi-objective only)

  bool empty() const { return objective.empty() && constraints.empty(); }
  // Checks every metric named (`require_metric` throws UserError for one the
  // problem does not report, at the place given) and every term's scale and
  // weight, before any evaluation.
  void Check(const std::function<void(const std::string& metric, const SourceLocation& where)>&
                 require_metric) const;
  // The objective (objectives, for a multi-objective problem) and constraint
  // values of `metrics`, which holds every metric the goals name.
  void Score(const Metrics& metrics, FitnessResult* result) const;
  // The first metric the goals name that `metrics` leaves absent (not
  // computed at this design, Metrics::AddAbsent), or "": a design whose goal
  // is not computed cannot be scored.
  std::string FirstAbsentMetric(const Metrics& metrics) const;
  // The failed result of a design whose goal `metric` is absent.
  static FitnessResult AbsentGoal(const std::string& metric);
};

// The metrics of a multi-objective problem: 2 or 3, none twice (UserError at
// `where`, key objectives.metrics, otherwise).
void CheckObjectiveMetrics(const std::vector<std::string>& metrics, const SourceLocation& where);

}  // namespace railopt::optim
