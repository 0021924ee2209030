// A design problem over a railopt Model: variables are model keys, the objective
// is a weighted sum of metrics, constraints bound metrics (include/railopt/optim/goals.h). The
// problem's coordinates are the unit box (see DesignSpace).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/optim/design_space.h>
#include <railopt/optim/goals.h>
#include <railopt/optim/problem.h>
#include <railopt/optim/scenarios.h>

namespace railopt::optim {

// What a ModelProblem is made of, so that another process (a worker of a
// distributed study, include/railopt/runner/cluster/cluster.h) can rebuild the same problem: the
// model's registered name, every parameter's value, the design space and the
// goals.
struct ModelProblemDefinition {
  std::string model_name;
  std::vector<std::pair<std::string, ParameterValue>> base;  // every key, in schema order
  std::vector<Variable> variables;
  std::vector<ObjectiveTerm> objective;
  std::vector<MetricConstraint> constraints;
  std::vector<std::string> objective_metrics;  // multi-objective problems only
  // A problem over (design, scenario) pairs: each scenario's values over `base`.
  std::vector<std::vector<std::pair<std::string, ParameterValue>>> scenario_sets;
};

class ModelProblem final : public Problem {
 public:
  // Checks the design space, and that every metric named exists, before any
  // evaluation (UserError otherwise). `base` must belong to `model`'s schema.
  ModelProblem(std::unique_ptr<Model> model, const ParameterSet& base, DesignSpace space,
               std::vector<ObjectiveTerm> objective, std::vector<MetricConstraint> constraints);
  ModelProblem(const ModelProblem& other);

  // A multi-objective problem: minimize the metrics `objective_metrics` (2 or 3)
  // together; Fitness() fills FitnessResult::objectives with their values.
  static std::unique_ptr<ModelProblem> MultiObjective(std::unique_ptr<Model> model,
                                                      const ParameterSet& base, DesignSpace space,
                                                      std::vector<std::string> objective_metrics,
                                                      std::vector<MetricConstraint> constraints,
                                                      SourceLocation where);

  // A problem without goals: Fitness() reports the model's metrics at a point
  // (objective 0, no constraints). For evaluating, on a second model, designs
  // another problem found.
  static std::unique_ptr<ModelProblem> MetricsOnly(std::unique_ptr<Model> model,
                                                   const ParameterSet& base, DesignSpace space);

  // A problem over (design, scenario) pairs, what a problem over operating
  // scenarios (include/railopt/optim/scenario_problem.h) farms out: a point is a design's
  // unit-box coordinates followed by a scenario's index (0 .. count - 1).
  // Fitness() reports the model's metrics for the design in that scenario,
  // with `base` and the scenario's set as its parameters (UserError, at the
  // scenario, for a key or value the schema refuses). The scenarios'
  // parameters are built here, once: a pair costs a plain evaluation.
  static std::unique_ptr<ModelProblem> ScenarioPairs(std::unique_ptr<Model> model,
                                                     const ParameterSet& base, DesignSpace space,
                                                     const std::vector<Scenario>& scenarios);

  std::string name() const override;
  size_t dimension() const override { return space_.size() + (scenario_bases_.empty() ? 0 : 1); }
  std::vector<double> lower_bounds() const override;
  std::vector<double> upper_bounds() const override;
  size_t objective_count() const override {
    return goals_.objective_metrics.empty() ? 1 : goals_.objective_metrics.size();
  }
  size_t constraint_count() const override { return goals_.constraints.size(); }
  FitnessResult Fitness(const std::vector<double>& u) const override;
  // Exact gradients when the model has them for every variable (chain rule
  // through the unit-box map); otherwise drivers use finite differences.
  bool has_gradient() const override;
  bool Gradient(const std::vector<double>& u, std::vector<double>* objective_gradient,
                std::vector<std::vector<double>>* constraint_jacobian) const override;
  ThreadSafety thread_safety() const override { return model_->thread_safety(); }
  std::unique_ptr<Problem> Clone() const override;

  const DesignSpace& space() const { return space_; }
  const Model& model() const { return *model_; }
  // The model parameters at unit-box point u (of a pair problem: at the
  // design and in the scenario u names).
  ParameterSet ParametersAt(const std::vector<double>& u) const;

  ModelProblemDefinition definition() const;
  // The problem `definition` describes, over `model` (a fresh instance of the
  // model it names). Throws UserError when a value does not fit the model's
  // schema (a definition from a different build).
  static std::unique_ptr<ModelProblem> FromDefinition(std::unique_ptr<Model> model,
                                                      const ModelProblemDefinition& definition);

 private:
  struct NoGoals {};
  struct Rebuilt {};
  ModelProblem(Rebuilt, std::unique_ptr<Model> model, const ParameterSet& base,
               const ModelProblemDefinition& definition);
  ModelProblem(NoGoals, std::unique_ptr<Model> model, const ParameterSet& base, DesignSpace space);
  // scenario_bases_ from base_ and the sets (UserError at `where` of each).
  void SetScenarios(std::vector<std::vector<std::pair<std::string, ParameterValue>>> sets,
                    const std::vector<SourceLocation>& where);

  std::unique_ptr<Model> model_;
  ParameterSet base_;
  DesignSpace space_;
  Goals goals_;
  // A pair problem's: each scenario's values, and base_ with them applied.
  std::vector<std::vector<std::pair<std::string, ParameterValue>>> scenario_sets_;
  std::vector<ParameterSet> scenario_bases_;
};

}  // namespace railopt::optim
