#include <railopt/optim/model_problem.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include <railopt/core/deadline.h>

namespace railopt::optim {
namespace {

void RequireMetric(const Model& model, const std::string& metric, const SourceLocation& where) {
  const auto names = model.metric_names();
  if (std::find(names.begin(), names.end(), metric) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw UserError(where, "metric",
                    "model '" + std::string(model.name()) + "' has no metric '" + metric +
                        "' (it has: " + list + ")");
  }
}

// The same values bound to `schema` (each ModelProblem owns its model, and a
// ParameterSet refers to its model's schema).
ParameterSet Rebind(const ParameterSet& values, const ParameterSchema& schema) {
  ParameterSet bound(&schema);
  for (const auto& spec : schema.specs()) {
    RAILOPT_CHECK(values.schema().Find(spec.key) != nullptr,
                  "base parameters of another model: no key " + spec.key);
    bound.Set(spec.key, values.Value(spec.key), values.Source(spec.key));
  }
  return bound;
}

}  // namespace

ModelProblem::ModelProblem(std::unique_ptr<Model> model, const ParameterSet& base,
                           DesignSpace space, std::vector<ObjectiveTerm> objective,
                           std::vector<MetricConstraint> constraints)
    : model_(std::move(model)),
      base_(Rebind(base, model_->schema())),
      space_(std::move(space)),
      goals_{std::move(objective), std::move(constraints), {}} {
  space_.Validate(model_->schema());
  if (goals_.objective.empty()) throw UserError("the objective needs at least one term");
  goals_.Check([this](const std::string& metric, const SourceLocation& where) {
    RequireMetric(*model_, metric, where);
  });
}

ModelProblem::ModelProblem(NoGoals, std::unique_ptr<Model> model, const ParameterSet& base,
                           DesignSpace space)
    : model_(std::move(model)), base_(Rebind(base, model_->schema())), space_(std::move(space)) {
  space_.Validate(model_->schema());
}

void ModelProblem::SetScenarios(
    std::vector<std::vector<std::pair<std::string, ParameterValue>>> sets,
    const std::vector<SourceLocation>& where) {
  scenario_sets_ = std::move(sets);
  scenario_bases_.clear();
  for (size_t s = 0; s < scenario_sets_.size(); ++s) {
    ParameterSet parameters = base_;
    const SourceLocation& at = s < where.size() ? where[s] : SourceLocation{};
    for (const auto& [key, value] : scenario_sets_[s]) parameters.Set(key, value, at);
    scenario_bases_.push_back(std::move(parameters));
  }
}

std::unique_ptr<ModelProblem> ModelProblem::ScenarioPairs(std::unique_ptr<Model> model,
                                                          const ParameterSet& base,
                                                          DesignSpace space,
                                                          const std::vector<Scenario>& scenarios) {
  RAILOPT_CHECK(!scenarios.empty(), "a pair problem without scenarios");
  auto problem = MetricsOnly(std::move(model), base, std::move(space));
  std::vector<std::vector<std::pair<std::string, ParameterValue>>> sets;
  std::vector<SourceLocation> where;
  for (const auto& s : scenarios) {
    sets.push_back(s.set);
    where.push_back(s.where);
  }
  problem->SetScenarios(std::move(sets), where);
  return problem;
}

std::unique_ptr<ModelProblem> ModelProblem::MetricsOnly(std::unique_ptr<Model> model,
                                                        const ParameterSet& base,
                                                        DesignSpace space) {
  return std::unique_ptr<ModelProblem>(
      new ModelProblem(NoGoals{}, std::move(model), base, std::move(space)));
}

ModelProblem::ModelProblem(Rebuilt, std::unique_ptr<Model> model, const ParameterSet& base,
                           const ModelProblemDefinition& definition)
    : model_(std::move(model)),
      base_(Rebind(base, model_->schema())),
      space_(DesignSpace(definition.variables)),
      goals_{definition.objective, definition.constraints, definition.objective_metrics} {
  space_.Validate(model_->schema());
  if (!definition.scenario_sets.empty()) SetScenarios(definition.scenario_sets, {});
}

ModelProblemDefinition ModelProblem::definition() const {
  ModelProblemDefinition d;
  d.model_name = std::string(model_->name());
  for (const auto& spec : model_->schema().specs())
    d.base.emplace_back(spec.key, base_.Value(spec.key));
  d.variables = space_.variables();
  d.objective = goals_.objective;
  d.constraints = goals_.constraints;
  d.objective_metrics = goals_.objective_metrics;
  d.scenario_sets = scenario_sets_;
  return d;
}

std::unique_ptr<ModelProblem> ModelProblem::FromDefinition(
    std::unique_ptr<Model> model, const ModelProblemDefinition& definition) {
  ParameterSet base(&model->schema());
  const SourceLocation where{"<distributed problem>", 0};
  for (const auto& [key, value] : definition.base) base.Set(key, value, where);
  return std::unique_ptr<ModelProblem>(
      new ModelProblem(Rebuilt{}, std::move(model), base, definition));
}

ModelProblem::ModelProblem(const ModelProblem& other)
    : Problem(),
      model_(other.model_->Clone()),
      base_(Rebind(other.base_, model_->schema())),
      space_(other.space_),
      goals_(other.goals_),
      scenario_sets_(other.scenario_sets_) {
  for (const auto& parameters : other.scenario_bases_) {
    scenario_bases_.push_back(Rebind(parameters, model_->schema()));
  }
}

std::unique_ptr<ModelProblem> ModelProblem::MultiObjective(
    std::unique_ptr<Model> model, const ParameterSet& base, DesignSpace space,
    std::vector<std::string> objective_metrics, std::vector<MetricConstraint> constraints,
    SourceLocation where) {
  CheckObjectiveMetrics(objective_metrics, where);
  std::vector<ObjectiveTerm> terms;
  for (const auto& metric : objective_metrics) terms.push_back({metric, 1.0, 1.0, where});
  auto problem = std::make_unique<ModelProblem>(std::move(model), base, std::move(space),
                                                std::move(terms), std::move(constraints));
  problem->goals_.objective_metrics = std::move(objective_metrics);
  return problem;
}

std::string ModelProblem::name() const { return std::string(model_->name()); }

std::vector<double> ModelProblem::lower_bounds() const {
  return std::vector<double>(dimension(), 0.0);
}

std::vector<double> ModelProblem::upper_bounds() const {
  std::vector<double> upper(space_.size(), 1.0);
  if (!scenario_bases_.empty()) upper.push_back(static_cast<double>(scenario_bases_.size() - 1));
  return upper;
}

ParameterSet ModelProblem::ParametersAt(const std::vector<double>& u) const {
  RAILOPT_CHECK(u.size() == dimension(), "a point of the wrong dimension");
  const ParameterSet* base = &base_;
  if (!scenario_bases_.empty()) {
    const double index = u.back();
    RAILOPT_CHECK(index >= 0.0 && index < static_cast<double>(scenario_bases_.size()) &&
                      index == std::floor(index),
                  "a scenario index out of range");
    base = &scenario_bases_[static_cast<size_t>(index)];
  }
  ParameterSet parameters = *base;
  for (size_t i = 0; i < space_.size(); ++i) {
    // Clamp: algorithms may step a rounding error outside the box.
    const auto& v = space_.variables()[i];
    parameters.Set(v.key, std::clamp(v.FromUnit(u[i]), v.lower, v.upper), v.where);
  }
  return parameters;
}

FitnessResult ModelProblem::Fitness(const std::vector<double>& u) const {
  Evaluation evaluation;
  try {
    // Inside: a sampled value (a kValue variable) may lie outside its key's
    // valid range, a failed point like any other.
    const ParameterSet parameters = ParametersAt(u);
    model_->Validate(parameters);
    evaluation = model_->Evaluate(parameters, EvaluationOptions{});
  } catch (const UserError& error) {
    // Valid bounds one by one, but not together at this point (e.g. a supply
    // pressure below the chamber pressure): an infeasible point, not a crash.
    return FitnessResult::Failed(EvaluationStatus::kInfeasibleDesign, error.what());
  } catch (const core::EvaluationTimeout&) {
    throw;  // the runner that armed the time limit records it
  } catch (const std::exception& error) {
    // A model that throws anything else (memory exhausted by a huge grid, a
    // library's own exception) fails this point; the study goes on.
    return FitnessResult::Failed(EvaluationStatus::kInfeasibleDesign,
                                 std::string("evaluation error: ") + error.what());
  }
  if (!evaluation.ok()) return FitnessResult::Failed(evaluation.status, evaluation.reason);
  std::string bad;
  if (!evaluation.metrics.AllFinite(&bad)) {
    return FitnessResult::Failed(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");
  }
  if (const std::string absent = goals_.FirstAbsentMetric(evaluation.metrics); !absent.empty())
    return Goals::AbsentGoal(absent);
  FitnessResult result;
  goals_.Score(evaluation.metrics, &result);
  result.metrics = std::move(evaluation.metrics);
  return result;
}

bool ModelProblem::has_gradient() const {
  if (!goals_.objective_metrics.empty() || !scenario_bases_.empty()) return false;
  std::vector<std::string> keys;
  for (const auto& v : space_.variables()) keys.push_back(v.key);
  return model_->HasMetricGradients(keys);
}

bool ModelProblem::Gradient(const std::vector<double>& u, std::vector<double>* objective_gradient,
                            std::vector<std::vector<double>>* constraint_jacobian) const {
  if (!has_gradient()) return false;
  const ParameterSet parameters = ParametersAt(u);
  std::vector<std::string> keys, metrics;
  for (const auto& v : space_.variables()) keys.push_back(v.key);
  const auto& objective = goals_.objective;
  const auto& constraints = goals_.constraints;
  for (const auto& term : objective) metrics.push_back(term.metric);
  for (const auto& c : constraints) metrics.push_back(c.metric);
  std::vector<std::vector<double>> d;  // d metric / d key
  if (!model_->MetricGradients(parameters, keys, metrics, &d)) return false;
  // d value / d u of each variable's map (linear or log).
  const auto values = space_.FromUnit(u);
  std::vector<double> dvalue_du(keys.size());
  for (size_t j = 0; j < keys.size(); ++j) {
    const auto& v = space_.variables()[j];
    dvalue_du[j] = v.scale == Variable::Scale::kLog     ? values[j] * std::log(v.upper / v.lower)
                   : v.scale == Variable::Scale::kValue ? 1.0
                                                        : v.upper - v.lower;
  }
  objective_gradient->assign(keys.size(), 0.0);
  for (size_t i = 0; i < objective.size(); ++i) {
    for (size_t j = 0; j < keys.size(); ++j) {
      (*objective_gradient)[j] += objective[i].weight / objective[i].scale * d[i][j] * dvalue_du[j];
    }
  }
  constraint_jacobian->assign(constraints.size(), std::vector<double>(keys.size(), 0.0));
  for (size_t i = 0; i < constraints.size(); ++i) {
    const auto& c = constraints[i];
    const double norm = c.bound == 0.0 ? 1.0 : std::fabs(c.bound);
    const double sign = c.sense == MetricConstraint::Sense::kMax ? 1.0 : -1.0;
    for (size_t j = 0; j < keys.size(); ++j) {
      (*constraint_jacobian)[i][j] = sign / norm * d[objective.size() + i][j] * dvalue_du[j];
    }
  }
  return true;
}

std::unique_ptr<Problem> ModelProblem::Clone() const {
  return std::make_unique<ModelProblem>(*this);
}

}  // namespace railopt::optim
