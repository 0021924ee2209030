// Output spectra as an optional capability of a model (Model::spectral()):
// one-sided PSDs of named outputs on a caller's frequency grid for a parameter
// set. It is the model side of an identification from measured PSDs
// (include/railopt/identify/identify.h, docs/identification.md); any model that offers it can
// be identified.
//
// Thread safety: every method is const and may be called concurrently on one
// instance, whatever the owning model's thread_safety() says (an
// identification evaluates its runs on several threads).
#pragma once

#include <string>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/model/parameter.h>

namespace railopt {

// One output a SpectralModel computes.
struct SpectralOutput {
  std::string name;  // as a study's channels name it: "front_accel_g"
  // The unit of the output itself ("g", "in", "rad/s^2", "lb", "ft/s"); its PSD
  // is in unit^2/Hz. A unit the data columns' unit parser reads.
  std::string unit;
};

// The model side of an identification: output PSDs (one-sided, unit^2/Hz, in
// each output's unit) at given frequencies for a parameter set.
class SpectralModel {
 public:
  virtual ~SpectralModel() = default;
  // Every output the model computes, in a fixed order.
  virtual std::vector<SpectralOutput> Outputs() const = 0;
  // Throws UserError for an output name the model does not have.
  virtual void CheckOutputs(const std::vector<std::string>& outputs) const = 0;
  // psd->at(i) receives outputs[i] on f_hz. A numerical failure (unstable design)
  // is a status with *reason set, never an exception.
  virtual EvaluationStatus Compute(const ParameterSet& parameters, const std::vector<double>& f_hz,
                                   const std::vector<std::string>& outputs,
                                   std::vector<std::vector<double>>* psd,
                                   std::string* reason) const = 0;
};

}  // namespace railopt
