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

double MetricConstraint::Value(double metric_value) const {
  const double norm = bound == 0.0 ? 1.0 : std::fabs(bound);
  return sense == Sense::kMax ? (metric_value - bound) / norm : (bound - metric_value) / norm;
}

ModelProblem::ModelProblem(std::unique_ptr<Model> model, const ParameterSet& base,
                           DesignSpace space, std::vector<ObjectiveTerm> objective,
                           std::vector<MetricConstraint> constraints)
    : model_(std::move(model)),
      base_(Rebind(base, model_->schema())),
      space_(std::move(space)),
      objective_(std::move(objective)),
      constraints_(std::move(constraints)) {
  space_.Validate(model_->schema());
  if (objective_.empty()) throw UserError("the objective needs at least one term");
  for (const auto& term : objective_) {
    RequireMetric(*model_, term.metric, term.where);
    if (!(term.scale > 0.0) || !std::isfinite(term.scale)) {
      throw UserError(term.where, "scale", "objective scale must be > 0");
    }
    if (!std::isfinite(term.weight)) throw UserError(term.where, "weight", "weight must be finite");
  }
  for (const auto& c : constraints_) RequireMetric(*model_, c.metric, c.where);
}

ModelProblem::ModelProblem(NoGoals, std::unique_ptr<Model> model, const ParameterSet& base,
                           DesignSpace space)
    : model_(std::move(model)), base_(Rebind(base, model_->schema())), space_(std::move(space)) {
  space_.Validate(model_->schema());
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
      objective_(definition.objective),
      constraints_(definition.constraints),
      objective_metrics_(definition.objective_metrics) {
  space_.Validate(model_->schema());
}

ModelProblemDefinition ModelProblem::definition() const {
  ModelProblemDefinition d;
  d.model_name = std::string(model_->name());
  for (const auto& spec : model_->schema().specs())
    d.base.emplace_back(spec.key, base_.Value(spec.key));
  d.variables = space_.variables();
  d.objective = objective_;
  d.constraints = constraints_;
  d.objective_metrics = objective_metrics_;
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
      objective_(other.objective_),
      constraints_(other.constraints_),
      objective_metrics_(other.objective_metrics_) {}

std::unique_ptr<ModelProblem> ModelProblem::MultiObjective(
    std::unique_ptr<Model> model, const ParameterSet& base, DesignSpace space,
    std::vector<std::string> objective_metrics, std::vector<MetricConstraint> constraints,
    SourceLocation where) {
  if (objective_metrics.size() < 2 || objective_metrics.size() > 3) {
    throw UserError(where, "objectives.metrics", "give 2 or 3 metrics to minimize together");
  }
  for (size_t i = 0; i < objective_metrics.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (objective_metrics[i] == objective_metrics[j]) {
        throw UserError(where, "objectives.metrics", "metric '" + objective_metrics[i] + "' twice");
      }
    }
  }
  std::vector<ObjectiveTerm> terms;
  for (const auto& metric : objective_metrics) terms.push_back({metric, 1.0, 1.0, where});
  auto problem = std::make_unique<ModelProblem>(std::move(model), base, std::move(space),
                                                std::move(terms), std::move(constraints));
  problem->objective_metrics_ = std::move(objective_metrics);
  return problem;
}

std::string ModelProblem::name() const { return std::string(model_->name()); }

std::vector<double> ModelProblem::lower_bounds() const {
  return std::vector<double>(space_.size(), 0.0);
}

std::vector<double> ModelProblem::upper_bounds() const {
  return std::vector<double>(space_.size(), 1.0);
}

ParameterSet ModelProblem::ParametersAt(const std::vector<double>& u) const {
  ParameterSet parameters = base_;
  const auto values = space_.FromUnit(u);
  for (size_t i = 0; i < values.size(); ++i) {
    // Clamp: algorithms may step a rounding error outside the box.
    const auto& v = space_.variables()[i];
    parameters.Set(v.key, std::clamp(values[i], v.lower, v.upper), v.where);
  }
  return parameters;
}

FitnessResult ModelProblem::Fitness(const std::vector<double>& u) const {
  ParameterSet parameters = ParametersAt(u);
  Evaluation evaluation;
  try {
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
  FitnessResult result;
  if (objective_metrics_.empty()) {
    for (const auto& term : objective_) {
      result.objective += term.weight * evaluation.metrics.Get(term.metric) / term.scale;
    }
  } else {
    for (const auto& metric : objective_metrics_) {
      result.objectives.push_back(evaluation.metrics.Get(metric));
    }
    result.objective = result.objectives.front();
  }
  for (const auto& c : constraints_) {
    result.constraints.push_back(c.Value(evaluation.metrics.Get(c.metric)));
  }
  result.metrics = std::move(evaluation.metrics);
  return result;
}

bool ModelProblem::has_gradient() const {
  if (!objective_metrics_.empty()) return false;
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
  for (const auto& term : objective_) metrics.push_back(term.metric);
  for (const auto& c : constraints_) metrics.push_back(c.metric);
  std::vector<std::vector<double>> d;  // d metric / d key
  if (!model_->MetricGradients(parameters, keys, metrics, &d)) return false;
  // d value / d u of each variable's map (linear or log).
  const auto values = space_.FromUnit(u);
  std::vector<double> dvalue_du(keys.size());
  for (size_t j = 0; j < keys.size(); ++j) {
    const auto& v = space_.variables()[j];
    dvalue_du[j] = v.scale == Variable::Scale::kLog ? values[j] * std::log(v.upper / v.lower)
                                                    : v.upper - v.lower;
  }
  objective_gradient->assign(keys.size(), 0.0);
  for (size_t i = 0; i < objective_.size(); ++i) {
    for (size_t j = 0; j < keys.size(); ++j) {
      (*objective_gradient)[j] +=
          objective_[i].weight / objective_[i].scale * d[i][j] * dvalue_du[j];
    }
  }
  constraint_jacobian->assign(constraints_.size(), std::vector<double>(keys.size(), 0.0));
  for (size_t i = 0; i < constraints_.size(); ++i) {
    const auto& c = constraints_[i];
    const double norm = c.bound == 0.0 ? 1.0 : std::fabs(c.bound);
    const double sign = c.sense == MetricConstraint::Sense::kMax ? 1.0 : -1.0;
    for (size_t j = 0; j < keys.size(); ++j) {
      (*constraint_jacobian)[i][j] = sign / norm * d[objective_.size() + i][j] * dvalue_du[j];
    }
  }
  return true;
}

std::unique_ptr<Problem> ModelProblem::Clone() const {
  return std::make_unique<ModelProblem>(*this);
}

}  // namespace railopt::optim
