#include <railopt/optim/correction_surface.h>

#include <dlib/svm/kernel.h>
#include <dlib/svm/krr_trainer.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <railopt/core/error.h>

namespace railopt::optim {

using KrrSample = dlib::matrix<double, 0, 1>;
using KrrKernel = dlib::radial_basis_kernel<KrrSample>;

struct CorrectionSurface::Fitted {
  dlib::decision_function<KrrKernel> function;
};

namespace {

KrrSample ToSample(const std::vector<double>& x) {
  KrrSample s(static_cast<long>(x.size()));
  for (size_t k = 0; k < x.size(); ++k) s(static_cast<long>(k)) = x[k];
  return s;
}

// Kernel widths tried, as gamma times the box's dimension: from a surface that
// varies over the whole box (0.1) to one that varies between neighbouring
// designs of a front (30: e^-1 at a distance 0.18 of a unit edge in 1-D).
constexpr double kGammaTimesDimension[] = {0.1, 0.3, 1.0, 3.0, 10.0, 30.0};

}  // namespace

CorrectionSurface CorrectionSurface::Fit(const std::vector<std::vector<double>>& x,
                                         const std::vector<double>& y) {
  RAILOPT_CHECK(x.size() == y.size(), "one value per sample");
  CorrectionSurface s;
  s.samples_ = y.size();
  if (y.empty()) return s;
  for (double v : y) RAILOPT_CHECK(std::isfinite(v), "finite sample values");
  s.mean_ = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
  s.lowest_ = *std::min_element(y.begin(), y.end());
  s.highest_ = *std::max_element(y.begin(), y.end());
  if (y.size() < kMinimumSamples || s.highest_ == s.lowest_) return s;

  std::vector<KrrSample> samples;
  for (const auto& point : x) {
    RAILOPT_CHECK(point.size() == x.front().size(), "samples of one dimension");
    samples.push_back(ToSample(point));
  }
  std::vector<double> centred(y.size());
  for (size_t i = 0; i < y.size(); ++i) centred[i] = y[i] - s.mean_;
  const double dimension = static_cast<double>(std::max<size_t>(x.front().size(), 1));
  double best_error = std::numeric_limits<double>::infinity();
  for (const double c : kGammaTimesDimension) {
    dlib::krr_trainer<KrrKernel> trainer;
    trainer.set_kernel(KrrKernel(c / dimension));
    // Every sample in the basis: no random subset, so the fit is reproducible.
    trainer.set_max_basis_size(static_cast<unsigned long>(samples.size()) + 1);
    std::vector<double> loo;
    double lambda = 0.0;
    auto function = trainer.train(samples, centred, loo, lambda);
    double error = 0.0;
    for (size_t i = 0; i < y.size(); ++i) error += (loo[i] - centred[i]) * (loo[i] - centred[i]);
    error = std::sqrt(error / static_cast<double>(y.size()));
    // Strictly better only: on a tie the smoother surface (smaller gamma) stays.
    if (error < best_error) {
      best_error = error;
      s.fitted_ = std::make_shared<const Fitted>(Fitted{std::move(function)});
      s.gamma_ = c / dimension;
      s.lambda_ = lambda;
      s.loo_rms_ = error;
    }
  }
  return s;
}

double CorrectionSurface::operator()(const std::vector<double>& x) const {
  if (!fitted_) return mean_;
  const double value = mean_ + fitted_->function(ToSample(x));
  return std::clamp(value, lowest_, highest_);
}

}  // namespace railopt::optim
