#include <railopt/runner/design/computed_metrics.h>

#include <algorithm>

#include <railopt/optim/scenarios.h>
#include <railopt/runner/design/design_study.h>

namespace railopt::runner {
namespace {

// The study's parameters with one scenario's set.
ParameterSet ScenarioParameters(const ResolvedModel& resolved, const optim::Scenario& scenario) {
  ParameterSet parameters = resolved.parameters;
  for (const auto& [key, value] : scenario.set) parameters.Set(key, value, scenario.where);
  return parameters;
}

void RequireComputedGoal(const DesignStudy& design, const ResolvedModel& resolved,
                         const std::string& metric, std::string_view role,
                         const SourceLocation& where, const std::string& key) {
  const Model& model = *resolved.model;
  if (design.scenarios.empty()) {
    RequireComputedMetric(model, resolved.parameters, metric, role, where, key);
    return;
  }
  const auto parsed = optim::ParseScenarioMetric(metric);
  if (!parsed) return;  // a plain name: the scenario problem refuses it
  for (const auto& scenario : design.scenarios) {
    if (parsed->kind == optim::ScenarioMetric::Kind::kInScenario &&
        parsed->scenario != scenario.name)
      continue;
    RequireComputedMetric(model, ScenarioParameters(resolved, scenario), parsed->metric, role,
                          where, key, "scenario '" + scenario.name + "' of " + metric);
  }
}

}  // namespace

void RequireComputedGoals(const DesignStudy& design, const ResolvedModel& resolved,
                          const optim::Goals& goals, const SourceLocation& objectives_where) {
  for (const auto& term : goals.objective)
    RequireComputedGoal(design, resolved, term.metric, "objective", term.where, "metric");
  for (const auto& metric : goals.objective_metrics)
    RequireComputedGoal(design, resolved, metric, "objective", objectives_where,
                        "objectives.metrics");
  for (const auto& c : goals.constraints)
    RequireComputedGoal(design, resolved, c.metric, "constraint", c.where, "metric");
}

std::string FirstComputedMetric(const ResolvedModel& resolved) {
  const std::vector<std::string> names = resolved.model->metric_names();
  const auto computed = std::find_if(names.begin(), names.end(), [&](const std::string& name) {
    return resolved.model->ComputesMetric(resolved.parameters, name, nullptr);
  });
  return computed != names.end() ? *computed : names.front();
}

}  // namespace railopt::runner
