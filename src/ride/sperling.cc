#include <railopt/ride/sperling.h>

#include <cmath>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::ride {
namespace {

// The lateral ("waagerecht") weighting is 1.25 times the vertical ("senkrecht").
constexpr double kLateralOverVertical = 1.25;
// W_z = (a B)^0.3 = (a^3 B^3)^(1/10).
constexpr double kWzExponent = 0.3;

}  // namespace

double SperlingWeighting(SperlingDirection direction, double f_hz) {
  RAILOPT_CHECK(f_hz >= 0.0 && std::isfinite(f_hz), "SperlingWeighting: f_hz must be >= 0");
  const double f2 = f_hz * f_hz;
  const double num = 1.911 * f2 + (0.25 * f2) * (0.25 * f2);
  const double re = 1.0 - 0.277 * f2;
  const double im = 1.563 * f_hz - 0.0368 * f2 * f_hz;
  const double b_vertical = 0.588 * std::sqrt(num / (re * re + im * im));
  return direction == SperlingDirection::kLateral ? kLateralOverVertical * b_vertical : b_vertical;
}

double SperlingWzSine(double amplitude_cm_s2, double f_hz, SperlingDirection direction) {
  RAILOPT_CHECK(amplitude_cm_s2 >= 0.0, "SperlingWzSine: amplitude must be >= 0");
  return std::pow(amplitude_cm_s2 * SperlingWeighting(direction, f_hz), kWzExponent);
}

double SperlingWz(const Spectrum& accel_in_s2, SperlingDirection direction) {
  RAILOPT_CHECK(accel_in_s2.frequency_hz.size() == accel_in_s2.psd.size(),
                "SperlingWz: frequency_hz and psd differ in size");
  // in/s^2 -> cm/s^2 (Sperling's unit).
  const double cm_per_in = units::FromInternal(1.0, "cm");
  Spectrum weighted;
  weighted.frequency_hz = accel_in_s2.frequency_hz;
  weighted.psd.resize(accel_in_s2.psd.size());
  for (size_t i = 0; i < accel_in_s2.psd.size(); ++i) {
    const double b = SperlingWeighting(direction, accel_in_s2.frequency_hz[i]);
    weighted.psd[i] = b * b * accel_in_s2.psd[i] * cm_per_in * cm_per_in;
  }
  const double a_b_rms = Rms(weighted, kSperlingMinFrequencyHz, kSperlingMaxFrequencyHz);
  // The sinusoid with this B-weighted rms has peak sqrt(2) a_B.
  return std::pow(std::sqrt(2.0) * a_b_rms, kWzExponent);
}

}  // namespace railopt::ride
