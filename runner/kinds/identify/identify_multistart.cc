#include "identify_multistart.h"

#include <cmath>
#include <limits>
#include <optional>

#include <railopt/core/error.h>
#include <railopt/optim/design_space.h>

namespace railopt::runner {

std::vector<std::vector<double>> LatinHypercubeStarts(
    const std::vector<identify::FitParameter>& parameters, size_t count, std::uint64_t seed) {
  std::vector<std::vector<double>> starts = optim::LatinHypercube(count, parameters.size(), seed);
  for (auto& point : starts) {
    for (size_t i = 0; i < parameters.size(); ++i) {
      const identify::FitParameter& p = parameters[i];
      const double u = point[i];
      point[i] = p.log_scale ? p.lower * std::pow(p.upper / p.lower, u)
                             : p.lower + u * (p.upper - p.lower);
      point[i] = std::min(std::max(point[i], p.lower), p.upper);  // rounding at the ends
    }
  }
  return starts;
}

MultiStartResult IdentifyMultiStart(const SpectralModel& model,
                                    const std::vector<identify::FitRun>& runs,
                                    const std::vector<identify::FitParameter>& parameters,
                                    const identify::IdentifyOptions& options, size_t count,
                                    std::uint64_t seed) {
  RAILOPT_CHECK(count >= 1, "IdentifyMultiStart: count >= 1");
  MultiStartResult result;
  std::optional<identify::IdentifySummary> best;
  std::optional<UserError> first_error;
  for (const std::vector<double>& start : LatinHypercubeStarts(parameters, count, seed)) {
    std::vector<identify::FitParameter> from = parameters;
    for (size_t i = 0; i < from.size(); ++i) from[i].initial = start[i];
    StartOutcome outcome{start, std::numeric_limits<double>::quiet_NaN(), 0, false, ""};
    try {
      identify::IdentifySummary summary = identify::Identify(model, runs, from, options);
      outcome.final_cost = summary.final_cost;
      outcome.iterations = summary.iterations;
      outcome.converged = summary.converged;
      if (!best || summary.final_cost < best->final_cost) {
        best = std::move(summary);
        result.best_start = result.starts.size();
      }
    } catch (const UserError& error) {  // the model fails at this start
      outcome.failure = error.message();
      if (!first_error) first_error = error;
    }
    result.starts.push_back(std::move(outcome));
  }
  if (!best) throw *first_error;
  result.best = std::move(*best);
  return result;
}

}  // namespace railopt::runner
