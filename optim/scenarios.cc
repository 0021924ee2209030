#include <railopt/optim/scenarios.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace railopt::optim {
namespace {

bool ScenarioNameCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

std::string Listed(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

constexpr std::pair<ScenarioMetric::Kind, std::string_view> kAggregates[] = {
    {ScenarioMetric::Kind::kMax, "max"},
    {ScenarioMetric::Kind::kMin, "min"},
    {ScenarioMetric::Kind::kMean, "mean"}};

// The value of model metric `index` (named `name`) in one scenario's metrics:
// by position while they follow the model's order (every evaluation of a
// model reports the same list), else by name.
double MetricValue(const Metrics& metrics, size_t index, const std::string& name) {
  if (index < metrics.size() && metrics.name(index) == name) return metrics.value(index);
  return metrics.Get(name);
}

}  // namespace

void CheckScenarios(const std::vector<Scenario>& scenarios) {
  double weights = 0.0;
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const Scenario& s = scenarios[i];
    if (s.name.empty() || !std::all_of(s.name.begin(), s.name.end(), ScenarioNameCharacter)) {
      throw UserError(s.where, "scenarios.name",
                      "scenario name '" + s.name +
                          "': use letters, digits, '_', '-' and '.' (it becomes part of metric "
                          "names, NAME@" +
                          s.name + ")");
    }
    for (size_t j = 0; j < i; ++j) {
      if (scenarios[j].name == s.name) {
        throw UserError(s.where, "scenarios.name", "duplicate scenario name '" + s.name + "'");
      }
    }
    if (!std::isfinite(s.weight) || s.weight < 0.0) {
      throw UserError(s.where, "scenarios.weight",
                      "scenario '" + s.name + "': weight must be finite and >= 0");
    }
    weights += s.weight;
  }
  if (!scenarios.empty() && !(weights > 0.0)) {
    throw UserError(scenarios.front().where, "scenarios.weight",
                    "the scenarios' weights are all 0: mean(NAME) needs one > 0");
  }
}

std::optional<ScenarioMetric> ParseScenarioMetric(std::string_view name) {
  for (const auto& [kind, word] : kAggregates) {
    if (name.size() > word.size() + 2 && name.substr(0, word.size()) == word &&
        name[word.size()] == '(' && name.back() == ')') {
      return ScenarioMetric{
          kind, std::string(name.substr(word.size() + 1, name.size() - word.size() - 2)), ""};
    }
  }
  const size_t at = name.rfind('@');
  if (at == std::string_view::npos || at == 0 || at + 1 == name.size()) return std::nullopt;
  return ScenarioMetric{ScenarioMetric::Kind::kInScenario, std::string(name.substr(0, at)),
                        std::string(name.substr(at + 1))};
}

std::string_view AggregateName(ScenarioMetric::Kind kind) {
  for (const auto& [aggregate, word] : kAggregates) {
    if (aggregate == kind) return word;
  }
  return "";
}

std::string ScenarioMetricName(const ScenarioMetric& metric) {
  if (metric.kind == ScenarioMetric::Kind::kInScenario)
    return metric.metric + "@" + metric.scenario;
  return std::string(AggregateName(metric.kind)) + "(" + metric.metric + ")";
}

ScenarioAggregation::ScenarioAggregation(std::vector<std::string> model_metrics,
                                         const std::vector<Scenario>& scenarios)
    : model_metrics_(std::move(model_metrics)) {
  CheckScenarios(scenarios);
  RAILOPT_CHECK(!scenarios.empty(), "an aggregation over no scenario");
  for (const auto& s : scenarios) {
    scenarios_.push_back(s.name);
    weights_.push_back(s.weight);
    weight_sum_ += s.weight;
  }
  Metrics::NameList names;
  names.reserve(model_metrics_.size() * (scenarios_.size() + 3));
  for (const auto& metric : model_metrics_) {
    for (const auto& s : scenarios_) {
      names.push_back(ScenarioMetricName({ScenarioMetric::Kind::kInScenario, metric, s}));
    }
    for (const auto& [kind, word] : kAggregates) {
      names.push_back(ScenarioMetricName({kind, metric, ""}));
    }
  }
  names_ = Metrics::MakeNameList(std::move(names));
}

void ScenarioAggregation::RequireMetric(const std::string& metric,
                                        const SourceLocation& where) const {
  const bool model_has = [this](const std::string& m) {
    return std::find(model_metrics_.begin(), model_metrics_.end(), m) != model_metrics_.end();
  }(metric);
  if (model_has) {
    throw UserError(where, "metric",
                    "'" + metric + "' differs between the [[scenarios]]: name max(" + metric +
                        "), min(" + metric + "), mean(" + metric + ") or " + metric +
                        "@SCENARIO (scenarios: " + Listed(scenarios_) + ")");
  }
  const auto parsed = ParseScenarioMetric(metric);
  if (!parsed) {
    throw UserError(where, "metric",
                    "no metric '" + metric +
                        "': a study over [[scenarios]] reports NAME@SCENARIO, max(NAME), "
                        "min(NAME) and mean(NAME) for each metric NAME of the model");
  }
  if (std::find(model_metrics_.begin(), model_metrics_.end(), parsed->metric) ==
      model_metrics_.end()) {
    throw UserError(where, "metric",
                    "'" + metric + "': the model has no metric '" + parsed->metric +
                        "' (it has: " + Listed(model_metrics_) + ")");
  }
  if (parsed->kind == ScenarioMetric::Kind::kInScenario &&
      std::find(scenarios_.begin(), scenarios_.end(), parsed->scenario) == scenarios_.end()) {
    throw UserError(where, "metric",
                    "'" + metric + "': no scenario '" + parsed->scenario +
                        "' (scenarios: " + Listed(scenarios_) + ")");
  }
}

FitnessResult ScenarioAggregation::Aggregate(std::span<const FitnessResult> per_scenario) const {
  RAILOPT_CHECK(per_scenario.size() == scenarios_.size(), "one result per scenario");
  // -1: no scenario measured its time (the caller measures the design's).
  double wall_time_s = -1.0;
  for (size_t s = 0; s < per_scenario.size(); ++s) {
    const FitnessResult& r = per_scenario[s];
    if (!r.evaluated()) return FitnessResult::NotEvaluated();
    if (!r.ok()) {
      return FitnessResult::Failed(r.status, "scenario '" + scenarios_[s] + "': " + r.reason);
    }
    if (r.wall_time_s >= 0.0) wall_time_s = std::max(wall_time_s, 0.0) + r.wall_time_s;
  }
  FitnessResult result;
  result.metrics = Metrics(names_);
  for (size_t m = 0; m < model_metrics_.size(); ++m) {
    const std::string& name = model_metrics_[m];
    double largest = -std::numeric_limits<double>::infinity();
    double smallest = std::numeric_limits<double>::infinity(), weighted = 0.0;
    bool absent = false;  // in a scenario: then max, min and mean are not known either
    for (size_t s = 0; s < per_scenario.size(); ++s) {
      const double value = MetricValue(per_scenario[s].metrics, m, name);
      result.metrics.AddRecorded((*names_)[result.metrics.size()], value);
      absent = absent || Metrics::IsAbsent(value);
      largest = std::max(largest, value);
      smallest = std::min(smallest, value);
      weighted += weights_[s] * value;
    }
    for (const double aggregate : {largest, smallest, weighted / weight_sum_}) {
      const std::string& aggregate_name = (*names_)[result.metrics.size()];
      if (absent) {
        result.metrics.AddAbsent(aggregate_name);
      } else {
        result.metrics.Add(aggregate_name, aggregate);
      }
    }
  }
  result.wall_time_s = wall_time_s;
  return result;
}

}  // namespace railopt::optim
