#include <railopt/ride/iso2631.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::ride {
namespace {

// --- ISO 2631-1974/1978 -------------------------------------------------------
// Horizontal (a_x, a_y) fatigue-decreased proficiency boundary: rms acceleration
// (m/s^2) on the 1-2 Hz plateau for the standard's nine exposure times. Source
// and cross-checks: docs/ride-indices.md, "ISO 2631-1974".
struct ExposurePoint {
  double hours;
  double plateau_m_s2;
};
constexpr std::array<ExposurePoint, 9> kHorizontalFdpPlateau = {{
    {1.0 / 60.0, 2.00},   // 1 min
    {16.0 / 60.0, 1.50},  // 16 min
    {25.0 / 60.0, 1.25},  // 25 min
    {1.0, 0.850},
    {2.5, 0.500},
    {4.0, 0.355},
    {8.0, 0.224},
    {16.0, 0.150},
    {24.0, 0.100},
}};
// Reduced comfort = FDP / 3.15 (10 dB lower); exposure limit = FDP x 2 (6 dB higher).
constexpr double kReducedComfortDivisor = 3.15;
constexpr double kExposureLimitFactor = 2.0;
// Edge tolerance: nominal 80 Hz is the exact centre 79.43 Hz; both are "in range".
constexpr double kEdgeTolerance = 0.02;
constexpr double kExposureTolerance = 1e-9;

double PlateauFdp_m_s2(double hours) {
  // Log-log interpolation between the tabulated exposure times (the standard's
  // exposure-time figure draws straight lines between them on log axes).
  const auto& t = kHorizontalFdpPlateau;
  if (hours <= t.front().hours) return t.front().plateau_m_s2;
  for (size_t i = 1; i < t.size(); ++i) {
    if (hours <= t[i].hours) {
      const double u = std::log(hours / t[i - 1].hours) / std::log(t[i].hours / t[i - 1].hours);
      return t[i - 1].plateau_m_s2 * std::pow(t[i].plateau_m_s2 / t[i - 1].plateau_m_s2, u);
    }
  }
  return t.back().plateau_m_s2;
}

// --- ISO 2631-1:1997 Annex A / ISO 8041 Table 3.1 weighting filters -----------
// f in Hz; an infinite corner frequency removes the section.
struct WeightingParameters {
  double f1, f2;          // band limiting, 2nd-order Butterworth (Q = 1/sqrt 2)
  double f3, f4, q4;      // acceleration-velocity transition
  double f5, q5, f6, q6;  // upward step
  double gain;            // K
};
constexpr double kInf = std::numeric_limits<double>::infinity();
WeightingParameters ParametersOf(Weighting w) {
  switch (w) {
    case Weighting::kWd:
      return {0.4, 100.0, 2.0, 2.0, 0.63, kInf, 1.0, kInf, 1.0, 1.0};
    case Weighting::kWk:
      return {0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0};
    case Weighting::kWb:
      return {0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024};
    case Weighting::kWc:
      return {0.4, 100.0, 8.0, 8.0, 0.63, kInf, 1.0, kInf, 1.0, 1.0};
  }
  RAILOPT_CHECK(false, "unknown ride::Weighting");
}

}  // namespace

double Iso2631_1974HorizontalLimit(double center_hz, double exposure_hours,
                                   Iso1974Boundary boundary) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(center_hz >= kIso1974MinFrequencyHz * (1.0 - kEdgeTolerance) &&
        center_hz <= kIso1974MaxFrequencyHz * (1.0 + kEdgeTolerance))) {
    return nan;
  }
  if (!(exposure_hours >= kIso1974MinExposureHours * (1.0 - kExposureTolerance) &&
        exposure_hours <= kIso1974MaxExposureHours * (1.0 + kExposureTolerance))) {
    return nan;
  }
  // Flat 1-2 Hz, then constant velocity (a proportional to f) up to 80 Hz.
  double a_m_s2 = PlateauFdp_m_s2(exposure_hours) * std::max(1.0, center_hz / 2.0);
  switch (boundary) {
    case Iso1974Boundary::kReducedComfort:
      a_m_s2 /= kReducedComfortDivisor;
      break;
    case Iso1974Boundary::kFatigueDecreasedProficiency:
      break;
    case Iso1974Boundary::kExposureLimit:
      a_m_s2 *= kExposureLimitFactor;
      break;
  }
  return units::ToInternal(a_m_s2, "m/s^2");
}

double Iso2631_1974MaxBandRatio(const std::vector<BandRms>& bands, double exposure_hours,
                                Iso1974Boundary boundary) {
  RAILOPT_CHECK(exposure_hours >= kIso1974MinExposureHours * (1.0 - kExposureTolerance) &&
                    exposure_hours <= kIso1974MaxExposureHours * (1.0 + kExposureTolerance),
                "Iso2631_1974MaxBandRatio: exposure_hours outside [1/60, 24]");
  double worst = 0.0;
  for (const BandRms& band : bands) {
    const double limit = Iso2631_1974HorizontalLimit(band.center_hz, exposure_hours, boundary);
    if (std::isnan(limit)) continue;  // outside 1-80 Hz
    worst = std::max(worst, band.rms / limit);
  }
  return worst;
}

namespace {

// |1 + s/(Q w) + (s/w)^2|^2 at s = j 2 pi f, with w = 2 pi fc: a 2nd-order section.
double SectionSquared(double f, double fc, double q) {
  const double r = f / fc;
  return (1.0 - r * r) * (1.0 - r * r) + (r / q) * (r / q);
}

// |H(f)|^2 of the weighting in real arithmetic (the vehicle model calls this on
// every grid point of every evaluation).
double WeightingSquared(const WeightingParameters& p, double f) {
  if (f == 0.0 || std::isinf(f)) return 0.0;  // the high pass removes dc
  // Band limiting, 2nd-order Butterworth (ISO 2631-1 eq A.1, A.2):
  // |high pass|^2 = r^4 / (1 + r^4), |low pass|^2 = 1 / (1 + r^4).
  const double r1 = f / p.f1;
  const double r2 = f / p.f2;
  double h2 = (r1 * r1 * r1 * r1) / (1.0 + r1 * r1 * r1 * r1) / (1.0 + r2 * r2 * r2 * r2);
  // a-v transition (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2) (eq A.3).
  if (std::isfinite(p.f4)) {
    const double num = std::isfinite(p.f3) ? 1.0 + (f / p.f3) * (f / p.f3) : 1.0;
    h2 *= num / SectionSquared(f, p.f4, p.q4);
  }
  // Upward step (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) (w5/w6)^2,
  // unity at high frequency (eq A.4).
  if (std::isfinite(p.f5) && std::isfinite(p.f6)) {
    const double k = (p.f5 / p.f6) * (p.f5 / p.f6);
    h2 *= SectionSquared(f, p.f5, p.q5) / SectionSquared(f, p.f6, p.q6) * (k * k);
  }
  return p.gain * p.gain * h2;
}

}  // namespace

double WeightingMagnitude(Weighting weighting, double f_hz) {
  RAILOPT_CHECK(f_hz >= 0.0 && !std::isnan(f_hz), "WeightingMagnitude: f_hz must be >= 0");
  return std::sqrt(WeightingSquared(ParametersOf(weighting), f_hz));
}

namespace {

// 1 + s/(Q w) + (s/w)^2 with w = 2 pi fc at s = j 2 pi f.
std::complex<double> Section(double f, double fc, double q) {
  const double r = f / fc;
  return {1.0 - r * r, r / q};
}

}  // namespace

std::complex<double> WeightingResponse(Weighting weighting, double f_hz) {
  RAILOPT_CHECK(f_hz >= 0.0 && !std::isnan(f_hz), "WeightingResponse: f_hz must be >= 0");
  const WeightingParameters p = ParametersOf(weighting);
  if (f_hz == 0.0 || std::isinf(f_hz)) return 0.0;
  constexpr double kButterworthQ = 0.7071067811865476;
  const std::complex<double> j(0.0, 1.0);
  // Band limiting (eq A.1, A.2): high pass (s/w1)^2 / section, low pass 1 / section.
  const double r1 = f_hz / p.f1;
  std::complex<double> h =
      -r1 * r1 / Section(f_hz, p.f1, kButterworthQ) / Section(f_hz, p.f2, kButterworthQ);
  if (std::isfinite(p.f4)) {  // a-v transition (eq A.3)
    const std::complex<double> num = std::isfinite(p.f3) ? 1.0 + j * (f_hz / p.f3) : 1.0;
    h *= num / Section(f_hz, p.f4, p.q4);
  }
  if (std::isfinite(p.f5) && std::isfinite(p.f6)) {  // upward step (eq A.4)
    const double k = (p.f5 / p.f6) * (p.f5 / p.f6);
    h *= Section(f_hz, p.f5, p.q5) / Section(f_hz, p.f6, p.q6) * k;
  }
  return p.gain * h;
}

Spectrum WeightedSpectrum(const Spectrum& spectrum, Weighting weighting) {
  RAILOPT_CHECK(spectrum.frequency_hz.size() == spectrum.psd.size(),
                "WeightedSpectrum: frequency_hz and psd differ in size");
  const WeightingParameters p = ParametersOf(weighting);
  Spectrum out;
  out.frequency_hz = spectrum.frequency_hz;
  out.psd.resize(spectrum.psd.size());
  for (size_t i = 0; i < spectrum.psd.size(); ++i) {
    const double f = spectrum.frequency_hz[i];
    RAILOPT_CHECK(f >= 0.0 && !std::isnan(f), "WeightedSpectrum: frequency must be >= 0");
    out.psd[i] = WeightingSquared(p, f) * spectrum.psd[i];
  }
  return out;
}

double WeightedRms(const Spectrum& spectrum, Weighting weighting) {
  return Rms(WeightedSpectrum(spectrum, weighting));
}

}  // namespace railopt::ride
