// Identify(): the fit in its steps (identify/identify_internal.h), and the
// options' names and checks.
#include <railopt/identify/identify.h>

#include <chrono>

#include "identify_internal.h"

namespace railopt::identify {

const char* ToString(SpectralCost cost) {
  return cost == SpectralCost::kLogSpectral ? "log-spectral" : "whittle";
}
const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}
const char* ToString(Derivatives derivatives) {
  return derivatives == Derivatives::kCentral ? "central" : "ridders";
}
const char* ToString(BinCorrelation correlation) {
  return correlation == BinCorrelation::kNone ? "none" : "hann";
}

bool IdentifyOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(loss_scale > 0.0) || !std::isfinite(loss_scale)) return fail("loss_scale must be > 0");
  if (!(relative_step > 0.0 && relative_step <= 0.1))
    return fail("relative_step must be in (0, 0.1]");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(function_tolerance > 0.0) || !(gradient_tolerance > 0.0) || !(parameter_tolerance > 0.0)) {
    return fail("tolerances must be > 0");
  }
  if (!(confidence_level > 0.0 && confidence_level < 1.0))
    return fail("confidence_level must be in (0, 1)");
  if (!(correlation_warning > 0.0 && correlation_warning < 1.0)) {
    return fail("correlation_warning must be in (0, 1)");
  }
  if (!(condition_warning > 1.0)) return fail("condition_warning must be > 1");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

IdentifySummary Identify(const SpectralModel& model, const std::vector<FitRun>& runs,
                         const std::vector<FitParameter>& parameters,
                         const IdentifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw UserError("identify options: " + error);
  internal::ValidateInputs(model, runs, parameters);

  // Setup and solve.
  internal::FitSetup setup(model, runs, parameters, options);
  internal::CheckInitialValues(setup);
  ceres::Problem problem;
  const std::vector<ceres::ResidualBlockId> blocks =
      internal::BuildProblem(options, &setup, &problem);
  IdentifySummary summary;
  internal::Solve(options, &problem, &summary);
  const Eigen::MatrixXd jacobian = internal::JacobianAtSolution(blocks, &problem, &summary);

  // Covariance (the sandwich needs the raw residuals of the channel fits).
  const Eigen::MatrixXd bread = internal::Bread(options, setup, &problem, &summary);
  double chi_square = 0.0;
  const std::vector<std::vector<double>> raw =
      internal::ChannelFits(setup, options, &summary, &chi_square);
  const Eigen::MatrixXd cov_x =
      internal::SandwichCovariance(setup, options, bread, jacobian, raw, &summary);

  // Diagnostics and the parameters in the keys' units.
  internal::GoodnessOfFit(setup.size(), chi_square, &summary);
  internal::IdentifiabilityWarnings(parameters, jacobian, options, &summary);
  internal::ParametersInKeyUnits(setup, options, cov_x, &summary);
  internal::ParameterWarnings(options, &summary);
  summary.model_evaluations = setup.evaluations.load();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace railopt::identify
