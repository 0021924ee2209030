// A force-excited single-mass oscillator with closed-form rms response: the
// smallest complete Model, used to test the runner, the CLI and the optimizer
// layer against exact answers.
//
//   m x'' + c x' + k x = F(t),  F white with one-sided PSD G (lbf^2/Hz)
//   rms x = sqrt(G / (4 k c)),  rms x' = sqrt(G / (4 m c))   (Crandall & Mark)
#pragma once

#include <railopt/model/model.h>

namespace railopt::analytic {

class OscillatorModel final : public Model {
 public:
  OscillatorModel();
  std::string_view name() const override { return "oscillator"; }
  std::string_view description() const override {
    return "single-mass oscillator under white force noise (closed form)";
  }
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::vector<std::string> metric_names() const override;
  Evaluation Evaluate(const ParameterSet& parameters,
                      const EvaluationOptions& options) const override;
  // Exact derivatives of the closed forms w.r.t. stiffness and damping.
  bool HasMetricGradients(const std::vector<std::string>& keys) const override;
  bool MetricGradients(const ParameterSet& parameters, const std::vector<std::string>& keys,
                       const std::vector<std::string>& metrics,
                       std::vector<std::vector<double>>* jacobian) const override;
  std::unique_ptr<Model> Clone() const override;

 private:
  ParameterSchema schema_;
};

}  // namespace railopt::analytic
