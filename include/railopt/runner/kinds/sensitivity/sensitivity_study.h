// The study kind "sensitivity" (runner/kinds/sensitivity/sensitivity_kind.cc): which
// uncertain inputs of a model matter for which metric, by Sobol indices or
// Morris screening (include/railopt/optim/sensitivity.h), and the metrics' mean, standard
// deviation and quantiles under the inputs' distributions. The contract is
// in docs/sensitivity.md.
//
//   [study]
//   kind = "sensitivity"
//   model = "vehicle.toml"
//   set = { "control.law" = "passive" }
//   [[inputs]]
//   key = "vehicle.conicity"
//   distribution = "uniform"        # uniform | normal | lognormal | triangular
//   lower = 0.03
//   upper = 0.07
//   [[correlations]]                # optional: of the inputs' normal scores
//   keys = ["vehicle.mc", "vehicle.icz"]
//   rho = 0.8
//   [sensitivity]
//   method = "sobol"                # sobol | morris
//   samples = 8192                  # sobol: N; morris: trajectories
//   seed = 3
//   metrics = ["rms_front_accel_g"]
#pragma once

#include <toml++/toml.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <railopt/optim/distributions.h>
#include <railopt/optim/problem.h>
#include <railopt/optim/sensitivity.h>
#include <railopt/runner/design/design_study.h>

namespace railopt::runner {

struct SensitivityInput {
  std::string key;
  std::string distribution;
  optim::DistributionParameters parameters;
  SourceLocation where;
};

struct SensitivitySpec final : DesignStudySpec {
  enum class Method { kSobol, kMorris } method = Method::kSobol;
  std::vector<SensitivityInput> inputs;
  std::shared_ptr<const optim::JointDistribution> joint;
  size_t samples = 1024;  // sobol: N; morris: trajectories
  size_t levels = 4;      // morris
  std::uint64_t seed = 1;
  optim::BootstrapOptions bootstrap;
  std::vector<std::string> metrics;  // default: every metric of the model
};

// Reads [study], [[inputs]], [[correlations]] and [sensitivity]; every key,
// distribution, parameter and metric is checked (UserError naming the file,
// line and key). The inputs become the study's design space: kValue
// variables, their bounds the distributions' supports.
void ParseSensitivity(const StudySource& source, const toml::table& root, const RunOptions& options,
                      SensitivitySpec* spec);

// The points a sensitivity study evaluates, in the inputs' values: the plan's
// (sobol: A, B, AB_g; morris: the trajectories), then the nominal design, every
// input at its median.
struct SensitivityPoints {
  optim::SaltelliPlan sobol;
  optim::MorrisPlan morris;
  std::vector<std::vector<double>> values;
};
SensitivityPoints MakeSensitivityPoints(const SensitivitySpec& spec);

// The summary's estimates from the plan's evaluations (the nominal one last):
// "indices" (sobol) or "elementary_effects" (morris) per metric and input, and
// (sobol) each metric's "mean", "std" and "quantiles". Estimates run on
// `threads` threads, one metric at a time each.
nlohmann::json SensitivityEstimates(const SensitivitySpec& spec, const SensitivityPoints& points,
                                    const std::vector<optim::FitnessResult>& results, int threads);

// The study's inputs as the summary lists them (key, distribution, parameters).
nlohmann::json SensitivityInputsJson(const SensitivitySpec& spec);

}  // namespace railopt::runner
