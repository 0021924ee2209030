#include <railopt/analytic/oscillator_model.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include <railopt/core/deadline.h>

namespace railopt::analytic {
namespace {

// Occupies the core as a real model would (no sleep), within the runner's
// per-evaluation deadline.
void SpinFor(double seconds) {
  if (seconds <= 0.0) return;
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(seconds));
  while (std::chrono::steady_clock::now() < until) core::CheckDeadline();
}

}  // namespace

OscillatorModel::OscillatorModel() {
  schema_.Add(ParameterSpec::Real("oscillator.mass", "slug", 1200.0, "m", "mass").Positive());
  schema_.Add(
      ParameterSpec::Real("oscillator.stiffness", "lb/in", 2500.0, "k", "spring rate").Positive());
  schema_.Add(ParameterSpec::Real("oscillator.damping", "lb-s/in", 200.0, "c",
                                  "viscous damping; c <= 0 is reported as unstable")
                  .Range(-1.0e9, 1.0e9));
  schema_.Add(ParameterSpec::Real("excitation.force_psd", "lb^2/Hz", 1.0e4, "G",
                                  "one-sided PSD of the white force")
                  .NonNegative());
  schema_.Add(ParameterSpec::Real("solver.busy_s", "s", 0.0, "",
                                  "CPU time each evaluation spends before its closed form: a model "
                                  "of a chosen cost, for measuring the engine's own overhead "
                                  "(docs/distributed.md)")
                  .Range(0.0, 60.0));
}

std::vector<std::string> OscillatorModel::metric_names() const {
  return {"rms_displacement_in", "rms_velocity_in_s", "natural_frequency_hz", "damping_ratio"};
}

Evaluation OscillatorModel::Evaluate(const ParameterSet& p, const EvaluationOptions&) const {
  const double m = p.Internal("oscillator.mass");  // slug -> lbf-s^2/in
  const double k = p.Real("oscillator.stiffness");
  const double c = p.Real("oscillator.damping");
  const double g = p.Real("excitation.force_psd");
  SpinFor(p.Real("solver.busy_s"));
  if (c <= 0.0) {
    return Evaluation::Failure(
        EvaluationStatus::kUnstable,
        "damping " + std::to_string(c) + " lb-s/in <= 0: no stationary response");
  }
  Evaluation evaluation;
  evaluation.metrics.Add("rms_displacement_in", std::sqrt(g / (4.0 * k * c)));
  evaluation.metrics.Add("rms_velocity_in_s", std::sqrt(g / (4.0 * m * c)));
  evaluation.metrics.Add("natural_frequency_hz", std::sqrt(k / m) / (2.0 * std::numbers::pi));
  evaluation.metrics.Add("damping_ratio", c / (2.0 * std::sqrt(k * m)));
  return evaluation;
}

bool OscillatorModel::HasMetricGradients(const std::vector<std::string>& keys) const {
  for (const auto& key : keys) {
    if (key != "oscillator.stiffness" && key != "oscillator.damping") return false;
  }
  return true;
}

bool OscillatorModel::MetricGradients(const ParameterSet& p, const std::vector<std::string>& keys,
                                      const std::vector<std::string>& metrics,
                                      std::vector<std::vector<double>>* jacobian) const {
  if (!HasMetricGradients(keys)) return false;
  const Evaluation e = Evaluate(p, EvaluationOptions{});
  if (!e.ok()) return false;
  const double k = p.Real("oscillator.stiffness");
  const double c = p.Real("oscillator.damping");
  jacobian->assign(metrics.size(), std::vector<double>(keys.size(), 0.0));
  for (size_t i = 0; i < metrics.size(); ++i) {
    const double value = e.metrics.Get(metrics[i]);
    for (size_t j = 0; j < keys.size(); ++j) {
      const bool wrt_k = keys[j] == "oscillator.stiffness";
      double d;  // each metric is a power law in k and c
      if (metrics[i] == "rms_displacement_in") {
        d = wrt_k ? -0.5 * value / k : -0.5 * value / c;
      } else if (metrics[i] == "rms_velocity_in_s") {
        d = wrt_k ? 0.0 : -0.5 * value / c;
      } else if (metrics[i] == "natural_frequency_hz") {
        d = wrt_k ? 0.5 * value / k : 0.0;
      } else if (metrics[i] == "damping_ratio") {
        d = wrt_k ? -0.5 * value / k : value / c;
      } else {
        return false;
      }
      (*jacobian)[i][j] = d;
    }
  }
  return true;
}

std::unique_ptr<Model> OscillatorModel::Clone() const {
  return std::make_unique<OscillatorModel>(*this);
}

}  // namespace railopt::analytic
