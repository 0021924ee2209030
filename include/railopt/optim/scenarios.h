// Operating scenarios: named sets of model parameters (a speed, a wheel
// conicity, a track class) in which every design of a study is evaluated, and
// the metric names that carry what the scenarios give. For each metric NAME of
// the model a design reports
//
//   NAME@SCENARIO   its value in that scenario, for every scenario
//   max(NAME)       the largest over the scenarios
//   min(NAME)       the smallest
//   mean(NAME)      sum_s w_s NAME@s / sum_s w_s, with the scenarios' weights
//
// and nothing else (a plain NAME would not say which scenario it is). A
// scenario that fails fails the design (docs/scenarios.md).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/model/model.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

struct Scenario {
  std::string name;     // letters, digits, '_', '-' and '.'
  double weight = 1.0;  // >= 0: its share of mean(NAME)
  // The scenario's parameters over the study's, each value in its key's unit.
  std::vector<std::pair<std::string, ParameterValue>> set;
  SourceLocation where;
};

// Names ok for NAME@SCENARIO and unique; weights finite, >= 0, not all 0.
// Throws UserError at the scenario's place, naming it.
void CheckScenarios(const std::vector<Scenario>& scenarios);

// What a metric name of a design over scenarios says.
struct ScenarioMetric {
  enum class Kind { kInScenario, kMax, kMin, kMean } kind = Kind::kInScenario;
  std::string metric;    // the model's metric
  std::string scenario;  // kInScenario only
};
// Reads NAME@SCENARIO, max(NAME), min(NAME) and mean(NAME); nullopt for any
// other name. Only the syntax: whether NAME and SCENARIO exist is not checked.
std::optional<ScenarioMetric> ParseScenarioMetric(std::string_view name);
std::string ScenarioMetricName(const ScenarioMetric& metric);
// "max", "min", "mean"; "" for kInScenario.
std::string_view AggregateName(ScenarioMetric::Kind kind);

// The metrics of a design from its evaluations in every scenario.
class ScenarioAggregation {
 public:
  ScenarioAggregation(std::vector<std::string> model_metrics,
                      const std::vector<Scenario>& scenarios);

  size_t scenario_count() const { return scenarios_.size(); }
  const std::vector<std::string>& scenario_names() const { return scenarios_; }
  // Every metric a design reports, in the order of its Metrics: for each model
  // metric, NAME@SCENARIO in scenario order, then max, min and mean.
  const std::vector<std::string>& names() const { return *names_; }
  // UserError at `where`, key "metric", for a name a design does not report:
  // a model metric without scenario or aggregate, an aggregate or NAME@... of
  // a metric the model lacks, an unknown scenario.
  void RequireMetric(const std::string& metric, const SourceLocation& where) const;

  // The design's result from `per_scenario` (its evaluation in each scenario,
  // in scenario order). The first scenario that failed fails the design, with
  // its status and the reason "scenario 'NAME': REASON"; a scenario skipped by
  // a stop leaves the design not evaluated. wall_time_s is the sum of the
  // scenarios' measured times (-1 when none measured its own).
  // Objectives and constraints are left to the caller.
  FitnessResult Aggregate(std::span<const FitnessResult> per_scenario) const;

 private:
  std::vector<std::string> model_metrics_;
  std::vector<std::string> scenarios_;
  std::vector<double> weights_;
  double weight_sum_ = 0.0;
  std::shared_ptr<const Metrics::NameList> names_;
};

}  // namespace railopt::optim
