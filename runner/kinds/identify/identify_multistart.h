// Multi-start identification (`fit.starts = N` of an identify study): N fits
// from the points of a Latin hypercube over the parameters' bounds (in each
// parameter's fit scale: log for a log-scaled one), the one of least final cost
// kept. A fit of several parameters can end in a local minimum of the spectral
// cost (a resonance matched on the wrong side); independent starts that agree
// on the least cost show it is not one. docs/identification.md "Multi-start".
#pragma once

#include <cstdint>
#include <vector>

#include <railopt/identify/identify.h>
#include <railopt/model/spectral.h>

namespace railopt::runner {

struct StartOutcome {
  std::vector<double> initial;  // the start, each parameter in its key's unit
  double final_cost = 0.0;      // NaN when the fit could not start there
  int iterations = 0;
  bool converged = false;
  std::string failure;  // why the fit could not start (the model failed there)
};

struct MultiStartResult {
  identify::IdentifySummary best;    // the fit of least final cost
  std::vector<StartOutcome> starts;  // in start order
  size_t best_start = 0;
};

// The starts: `count` Latin-hypercube points (seeded) within the bounds.
std::vector<std::vector<double>> LatinHypercubeStarts(
    const std::vector<identify::FitParameter>& parameters, size_t count, std::uint64_t seed);

// Fits from every start (count >= 1). Throws UserError when no start can fit
// (the first start's error).
MultiStartResult IdentifyMultiStart(const SpectralModel& model,
                                    const std::vector<identify::FitRun>& runs,
                                    const std::vector<identify::FitParameter>& parameters,
                                    const identify::IdentifyOptions& options, size_t count,
                                    std::uint64_t seed);

}  // namespace railopt::runner
