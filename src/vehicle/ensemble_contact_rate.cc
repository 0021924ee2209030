#include "ensemble_contact_rate.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include <railopt/vehicle/design_limits.h>

namespace railopt::vehicle {
namespace {

using Moments = Eigen::Vector4d;  // front stroke, front rate, rear stroke, rear rate

Moments AsVector(const StrokeMoments& m) {
  return {m.stroke_ms_in2[0], m.rate_ms_in2_s2[0], m.stroke_ms_in2[1], m.rate_ms_in2_s2[1]};
}

double RateAt(const Moments& y, double level, double offset) {
  double rate = 0.0;
  for (int k = 0; k < 2; ++k) {
    StrokeStatistics s;
    s.rms_in = std::sqrt(std::max(0.0, y[2 * k]));
    s.rate_rms_in_s = std::sqrt(std::max(0.0, y[2 * k + 1]));
    rate += LimitReachRatePerMin(s, level, offset);
  }
  return rate;
}

// d rate / d y by central differences: the rate is smooth in the moments, and
// a relative step of 1e-5 keeps the error far below the sampling error.
Moments RateGradient(const Moments& y, double level, double offset) {
  Moments g;
  for (int i = 0; i < 4; ++i) {
    const double h = 1e-5 * std::max(std::abs(y[i]), 1e-30);
    Moments up = y, down = y;
    up[i] += h;
    down[i] -= h;
    g[i] = (RateAt(up, level, offset) - RateAt(down, level, offset)) / (2.0 * h);
  }
  return g;
}

}  // namespace

EnsembleContactRate EnsembleRiceRate(const std::vector<StrokeMoments>& realizations, double level,
                                     double offset) {
  EnsembleContactRate out;
  out.std_error_per_min = std::numeric_limits<double>::quiet_NaN();
  if (realizations.empty()) return out;
  const double n = static_cast<double>(realizations.size());
  Moments mean = Moments::Zero();
  for (const StrokeMoments& r : realizations) mean += AsVector(r);
  mean /= n;
  out.rate_per_min = RateAt(mean, level, offset);
  if (realizations.size() < 2) return out;
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();
  for (const StrokeMoments& r : realizations) {
    const Moments d = AsVector(r) - mean;
    covariance += d * d.transpose();
  }
  covariance /= (n - 1.0);
  const Moments g = RateGradient(mean, level, offset);
  out.std_error_per_min = std::sqrt(std::max(0.0, g.dot(covariance * g) / n));
  return out;
}

}  // namespace railopt::vehicle
