// The input checks of Identify(): parameters against the model schema, runs
// against the model's outputs. Every failure is a UserError naming the
// parameter's location or the run's data file.
#include <set>

#include "identify_internal.h"

namespace railopt::identify::internal {
namespace {

void ValidateParameter(const ParameterSchema& schema, const FitParameter& p) {
  const ParameterSpec* spec = schema.Find(p.key);
  if (spec == nullptr) throw UserError(p.where, p.key, "the model has no parameter with this key");
  if (spec->kind != ParameterSpec::Kind::kReal) {
    throw UserError(p.where, p.key, "only real parameters can be fitted");
  }
  if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.lower < p.upper)) {
    throw UserError(p.where, p.key, "bounds must be finite with lower < upper");
  }
  for (double bound : {p.lower, p.upper}) {
    const std::string problem = spec->Check(bound);
    if (!problem.empty()) {
      throw UserError(p.where, p.key,
                      "bound " + Number(bound, 6) + " outside the key's range: " + problem);
    }
  }
  if (!(p.initial >= p.lower && p.initial <= p.upper)) {
    throw UserError(p.where, p.key,
                    "initial " + Number(p.initial, 6) + " outside [" + Number(p.lower, 6) + ", " +
                        Number(p.upper, 6) + "]");
  }
  if (p.log_scale && !(p.lower > 0.0)) {
    throw UserError(p.where, p.key, "a log-scaled parameter needs lower > 0");
  }
}

// Frequencies, degrees of freedom and the channels' measured PSDs of one run.
void ValidateRunData(const FitRun& run, const SourceLocation& where) {
  if (run.channels.empty()) throw UserError(where, "channels", "a run needs at least one channel");
  if (run.frequency_hz.size() < 2) {
    throw UserError(where, "fit.band_hz",
                    "fewer than 2 frequencies of the data lie in the fit band");
  }
  if (!(run.edof > 0.0) || !std::isfinite(run.edof)) {
    throw UserError(where, "averages", "degrees of freedom must be > 0");
  }
  for (size_t k = 0; k < run.frequency_hz.size(); ++k) {
    if (!(run.frequency_hz[k] > 0.0) ||
        (k > 0 && !(run.frequency_hz[k] > run.frequency_hz[k - 1]))) {
      throw UserError(where, "frequency_hz", "frequencies must be > 0 and increasing");
    }
  }
  for (const auto& c : run.channels) {
    if (c.measured.size() != run.frequency_hz.size()) {
      throw UserError(where, c.name, "channel has a different number of values than frequencies");
    }
    for (size_t k = 0; k < c.measured.size(); ++k) {
      if (!(c.measured[k] > 0.0) || !std::isfinite(c.measured[k])) {
        throw UserError(where, c.name,
                        "PSD at " + Number(run.frequency_hz[k], 6) +
                            " Hz is not positive and finite (a log-spectral or Whittle fit needs "
                            "S > 0 in the band)");
      }
    }
  }
}

void ValidateRun(const SpectralModel& model, const ParameterSchema& schema, const FitRun& run) {
  const SourceLocation where{run.source, 0};
  if (&run.base.schema() != &schema) {
    RAILOPT_CHECK(run.base.schema().specs().size() == schema.specs().size(),
                  "every run of one identification uses the same model schema");
  }
  ValidateRunData(run, where);
  std::vector<std::string> outputs;
  for (const auto& c : run.channels) outputs.push_back(c.output);
  try {
    model.CheckOutputs(outputs);
  } catch (const UserError& e) {
    throw UserError(where, "channels", e.message().empty() ? e.what() : e.message());
  }
}

}  // namespace

void ValidateInputs(const SpectralModel& model, const std::vector<FitRun>& runs,
                    const std::vector<FitParameter>& parameters) {
  if (parameters.empty()) throw UserError("identify: no parameters to fit");
  if (runs.empty()) throw UserError("identify: no data runs");
  std::set<std::string> keys;
  const ParameterSchema& schema = runs.front().base.schema();
  for (const auto& p : parameters) {
    if (!keys.insert(p.key).second) throw UserError(p.where, p.key, "parameter fitted twice");
    ValidateParameter(schema, p);
  }
  std::set<std::string> names;
  for (const auto& run : runs) {
    if (!names.insert(run.name).second) {
      throw UserError(SourceLocation{run.source, 0}, "data",
                      "duplicate run name '" + run.name + "'");
    }
    ValidateRun(model, schema, run);
  }
}

}  // namespace railopt::identify::internal
