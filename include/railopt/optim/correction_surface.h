// A smooth scalar function over a design problem's unit box, fitted to a few
// samples: the multi-fidelity correction of a cheap model by a costly one
// (docs/optimization.md, "Refinement"). Kernel ridge regression with a Gaussian
// radial-basis kernel k(a, b) = exp(-gamma |a - b|^2) (dlib's krr_trainer):
// the ridge parameter by dlib's leave-one-out cross-validation, the kernel
// width gamma from a grid by the least leave-one-out error, so that neither is
// tuned by hand. The samples' mean is subtracted before the fit. A prediction
// is clamped to the range of the samples: between and beyond the samples the
// surface never claims a correction larger than one observed.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace railopt::optim {

class CorrectionSurface {
 public:
  // The surface 0 everywhere (no samples).
  CorrectionSurface() = default;

  // Fits the samples (x[i] in the unit box, all of one size; y[i] finite).
  // Fewer than kMinimumSamples samples give their mean as a constant. The fit
  // is deterministic: the same samples in the same order give the same surface.
  static CorrectionSurface Fit(const std::vector<std::vector<double>>& x,
                               const std::vector<double>& y);

  // Three points are the fewest that a leave-one-out choice of two parameters
  // can judge.
  static constexpr size_t kMinimumSamples = 3;

  double operator()(const std::vector<double>& x) const;

  size_t samples() const { return samples_; }
  double gamma() const { return gamma_; }    // 0 for a constant surface
  double lambda() const { return lambda_; }  // the ridge parameter LOO chose
  // Root mean square of the leave-one-out residuals at the chosen gamma (0 for
  // a constant surface): the surface's own estimate of its error at a new design.
  double loo_rms() const { return loo_rms_; }

 private:
  struct Fitted;  // dlib's decision function (dlib stays out of this header)
  std::shared_ptr<const Fitted> fitted_;
  size_t samples_ = 0;
  double mean_ = 0.0, lowest_ = 0.0, highest_ = 0.0;
  double gamma_ = 0.0, lambda_ = 0.0, loo_rms_ = 0.0;
};

}  // namespace railopt::optim
