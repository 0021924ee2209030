#include <railopt/vehicle/sampled_controller.h>

#include <railopt/core/units.h>

namespace railopt::vehicle {

SampledController::SampledController(const SensorChain& chain, double step_s)
    : chain_(chain), tolerance_s_(1e-6 * step_s) {
  if (chain.filter_hz > 0.0)
    filter_ = ButterworthFilter(chain.filter_order, units::kTwoPi * chain.filter_hz);
}

void SampledController::Rates(const double* x, double input, double* rates) const {
  const int n = filter_.states();
  for (int i = 0; i < n; ++i) {
    double r = filter_.b[i] * input;
    for (int j = 0; j < n; ++j) r += filter_.a(i, j) * x[j];
    rates[i] = r;
  }
}

double SampledController::Filtered(const double* x, double input) const {
  double y = filter_.d * input;
  for (int j = 0; j < filter_.states(); ++j) y += filter_.c[j] * x[j];
  return y;
}

double SampledController::Step(int k, double t, double filtered) {
  // A continuous controller (no sampling) passes every step start's value.
  if (!(chain_.sample_hz > 0.0) || t + tolerance_s_ >= next_sample_s_[k]) {
    pending_[k].emplace_back(t, filtered);
    if (chain_.sample_hz > 0.0) next_sample_s_[k] += 1.0 / chain_.sample_hz;
  }
  // The newest sample whose computation has finished (taken + delay <= t).
  while (!pending_[k].empty() && pending_[k].front().first + chain_.delay_s <= t + tolerance_s_) {
    applied_[k] = pending_[k].front().second;
    pending_[k].pop_front();
  }
  return applied_[k];
}

}  // namespace railopt::vehicle
