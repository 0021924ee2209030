// A design problem over a railopt Model: variables are model keys, the objective
// is a weighted sum of metrics, constraints bound metrics. The problem's
// coordinates are the unit box (see DesignSpace).
//
//   objective = sum_i weight_i * metric_i / scale_i
//   constraint (max) g = (metric - max) / |max|,  (min) g = (min - metric) / |min|
//   (divided by 1 instead when the bound is 0), feasible when g <= 0.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/optim/design_space.h>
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

// What a ModelProblem is made of, so that another process (a worker of a
// distributed study, runner/cluster.h) can rebuild the same problem: the
// model's registered name, every parameter's value, the design space and the
// goals.
struct ModelProblemDefinition {
  std::string model_name;
  std::vector<std::pair<std::string, ParameterValue>> base;  // every key, in schema order
  std::vector<Variable> variables;
  std::vector<ObjectiveTerm> objective;
  std::vector<MetricConstraint> constraints;
  std::vector<std::string> objective_metrics;  // multi-objective problems only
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

  std::string name() const override;
  size_t dimension() const override { return space_.size(); }
  std::vector<double> lower_bounds() const override;
  std::vector<double> upper_bounds() const override;
  size_t objective_count() const override {
    return objective_metrics_.empty() ? 1 : objective_metrics_.size();
  }
  size_t constraint_count() const override { return constraints_.size(); }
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
  // The model parameters at unit-box point u.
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

  std::unique_ptr<Model> model_;
  ParameterSet base_;
  DesignSpace space_;
  std::vector<ObjectiveTerm> objective_;
  std::vector<MetricConstraint> constraints_;
  std::vector<std::string> objective_metrics_;  // multi-objective problems only
};

}  // namespace railopt::optim
