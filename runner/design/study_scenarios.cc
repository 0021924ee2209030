#include <railopt/runner/design/study_scenarios.h>

#include <algorithm>

#include <railopt/optim/model_problem.h>
#include <railopt/optim/scenario_problem.h>
#include <railopt/runner/design/computed_metrics.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

// SQLite's limit on the columns of a result (SQLITE_MAX_COLUMN as Debian
// builds it), and the scalar columns of the recorder's view case_values
// besides one per input and metric name (runner/record/recorder.cc).
constexpr size_t kMaxViewColumns = 2000;
constexpr size_t kScalarViewColumns = 7;

optim::Scenario ParseScenario(const std::string& path, const toml::node& node, size_t index,
                              const ResolvedModel& resolved, const DesignStudy& design) {
  const std::string context = "scenarios[" + std::to_string(index) + "].";
  const auto* table = node.as_table();
  if (table == nullptr) throw UserError(Where(path, node), context, "expected a table");
  CheckKeys(path, *table, context, {"name", "set", "weight"});
  optim::Scenario scenario;
  scenario.name = GetString(path, *table, "name", context, true);
  scenario.weight = GetNumber(path, *table, "weight", context, false, 1.0);
  scenario.where = Where(path, *table);
  const toml::node* set = table->get("set");
  if (set == nullptr) return scenario;  // the study's own operating point
  ParameterSet parameters = resolved.parameters;
  for (const Assignment& a : InlineAssignments(path, *set, context + "set")) {
    const auto& variables = design.space.variables();
    if (std::any_of(variables.begin(), variables.end(),
                    [&](const optim::Variable& v) { return v.key == a.key; })) {
      throw UserError(
          a.where, a.key,
          "scenario '" + scenario.name + "' sets a design variable (the design gives its value)");
    }
    Apply(a, &parameters);  // unknown key, wrong type or range, "NUMBER UNIT" converted
    scenario.set.emplace_back(a.key, parameters.Value(a.key));
  }
  resolved.model->Validate(parameters);
  return scenario;
}

}  // namespace

std::vector<optim::Scenario> ParseScenarios(const std::string& path, const toml::table& root,
                                            const ResolvedModel& resolved,
                                            const DesignStudy& design) {
  const toml::node* node = root.get("scenarios");
  if (node == nullptr) return {};
  const auto* list = node->as_array();
  if (list == nullptr || list->empty()) {
    throw UserError(Where(path, *node), "scenarios", "expected [[scenarios]] tables");
  }
  for (const char* single_point : {"verify", "step_check"}) {
    if (const toml::node* other = root.get(single_point)) {
      throw UserError(Where(path, *other), single_point,
                      std::string("[") + single_point +
                          "] checks designs at one operating point: a study with [[scenarios]] "
                          "cannot have it");
    }
  }
  std::vector<optim::Scenario> scenarios;
  for (size_t i = 0; i < list->size(); ++i) {
    scenarios.push_back(ParseScenario(path, (*list)[i], i, resolved, design));
  }
  optim::CheckScenarios(scenarios);
  const size_t metrics = resolved.model->metric_names().size();
  const size_t columns =
      kScalarViewColumns + design.space.size() + metrics * (scenarios.size() + 3);
  if (columns > kMaxViewColumns) {
    const size_t most = (kMaxViewColumns - kScalarViewColumns - design.space.size()) / metrics - 3;
    throw UserError(Where(path, *node), "scenarios",
                    std::to_string(scenarios.size()) + " scenarios of a model with " +
                        std::to_string(metrics) + " metrics make " + std::to_string(columns) +
                        " columns of the recorded cases (SQLite allows " +
                        std::to_string(kMaxViewColumns) + "): use at most " + std::to_string(most) +
                        " scenarios");
  }
  return scenarios;
}

std::unique_ptr<optim::Problem> MakeDesignProblem(const DesignStudy& design,
                                                  const ResolvedModel& resolved, optim::Goals goals,
                                                  int threads,
                                                  const SourceLocation& objectives_where) {
  const bool multi_objective = !goals.objective_metrics.empty();
  if (design.scenarios.empty()) {
    if (multi_objective) {
      return optim::ModelProblem::MultiObjective(resolved.model->Clone(), resolved.parameters,
                                                 design.space, goals.objective_metrics,
                                                 goals.constraints, objectives_where);
    }
    // Without goals (a sweep) the objective is irrelevant: the first metric.
    // (One it computes: a design whose goal is absent fails.)
    if (goals.empty()) goals.objective = {{FirstComputedMetric(resolved), 1.0, 1.0, {}}};
    return std::make_unique<optim::ModelProblem>(resolved.model->Clone(), resolved.parameters,
                                                 design.space, goals.objective, goals.constraints);
  }
  if (multi_objective) {
    optim::CheckObjectiveMetrics(goals.objective_metrics, objectives_where);
    // As terms too, so that their names are checked where they were written.
    goals.objective.clear();
    for (const auto& m : goals.objective_metrics)
      goals.objective.push_back({m, 1.0, 1.0, objectives_where});
  }
  auto pairs = optim::ModelProblem::ScenarioPairs(resolved.model->Clone(), resolved.parameters,
                                                  design.space, design.scenarios);
  optim::ScenarioAggregation aggregation(resolved.model->metric_names(), design.scenarios);
  return std::make_unique<optim::ScenarioProblem>(std::move(pairs), std::move(aggregation),
                                                  std::move(goals), threads);
}

}  // namespace railopt::runner
