#include <railopt/ride/spectrum.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include <railopt/core/error.h>

namespace railopt::ride {
namespace {

// The structural precondition of every integral here. A NaN or +inf psd value is
// deliberately not rejected: it propagates into the result (see spectrum.h).
void CheckGrid(const Spectrum& s) {
  RAILOPT_CHECK(s.frequency_hz.size() == s.psd.size(),
                "ride::Spectrum: frequency_hz and psd differ in size");
  for (size_t i = 0; i < s.frequency_hz.size(); ++i) {
    const double f = s.frequency_hz[i];
    RAILOPT_CHECK(std::isfinite(f) && f >= 0.0, "ride::Spectrum: frequency not finite or < 0");
    RAILOPT_CHECK(i == 0 || f > s.frequency_hz[i - 1],
                  "ride::Spectrum: frequency grid not strictly increasing");
    RAILOPT_CHECK(!(s.psd[i] < 0.0), "ride::Spectrum: negative psd value");
  }
}

// psd linearly interpolated at x inside interval i ([f_i, f_i+1]).
double InterpolateIn(const Spectrum& s, size_t i, double x) {
  const double f0 = s.frequency_hz[i];
  const double f1 = s.frequency_hz[i + 1];
  if (x == f0) return s.psd[i];
  if (x == f1) return s.psd[i + 1];
  return s.psd[i] + (s.psd[i + 1] - s.psd[i]) * ((x - f0) / (f1 - f0));
}

// Exact integral of the piecewise-linear interpolant over [lo, hi] clipped to the
// grid; the grid is already checked.
double MeanSquareUnchecked(const Spectrum& s, double lo, double hi) {
  const std::vector<double>& f = s.frequency_hz;
  const size_t n = f.size();
  if (n < 2) return 0.0;
  lo = std::max(lo, f.front());
  hi = std::min(hi, f.back());
  if (!(lo < hi)) return 0.0;
  // First interval whose upper end lies above lo.
  size_t i = static_cast<size_t>(std::upper_bound(f.begin(), f.end(), lo) - f.begin());
  i = (i == 0) ? 0 : i - 1;
  if (i > n - 2) i = n - 2;
  double sum = 0.0;
  for (; i + 1 < n && f[i] < hi; ++i) {
    const double x0 = std::max(lo, f[i]);
    const double x1 = std::min(hi, f[i + 1]);
    if (!(x0 < x1)) continue;
    sum += 0.5 * (InterpolateIn(s, i, x0) + InterpolateIn(s, i, x1)) * (x1 - x0);
  }
  return sum;
}

// 1/3-octave band edges are centre * 10^(+-1/20) (IEC 61260-1 base-10 system).
const double kHalfBandRatio = std::pow(10.0, 0.05);
// A limit given as a nominal centre (80 for 79.43) still selects its band.
constexpr double kCenterTolerance = 0.02;

}  // namespace

bool IsValid(const Spectrum& s, std::string* error) {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (s.frequency_hz.size() != s.psd.size()) {
    std::ostringstream m;
    m << "spectrum has " << s.frequency_hz.size() << " frequencies but " << s.psd.size()
      << " psd values";
    return fail(m.str());
  }
  for (size_t i = 0; i < s.frequency_hz.size(); ++i) {
    const double f = s.frequency_hz[i];
    const bool bad_frequency = !std::isfinite(f) || f < 0.0;
    const bool not_increasing = i > 0 && !(f > s.frequency_hz[i - 1]);
    const bool bad_psd = !std::isfinite(s.psd[i]) || s.psd[i] < 0.0;
    if (!bad_frequency && !not_increasing && !bad_psd) continue;
    std::ostringstream m;  // only on the way out: a stream per value costs more than the check
    if (bad_frequency) {
      m << "frequency_hz[" << i << "] = " << f << " is not a finite value >= 0";
      return fail(m.str());
    }
    if (not_increasing) {
      m << "frequency_hz[" << i << "] = " << f << " does not exceed frequency_hz[" << i - 1
        << "] = " << s.frequency_hz[i - 1] << " (grid must be strictly increasing)";
      return fail(m.str());
    }
    m << "psd[" << i << "] = " << s.psd[i] << " is not a finite value >= 0";
    return fail(m.str());
  }
  return true;
}

double MeanSquare(const Spectrum& spectrum, double f_lo_hz, double f_hi_hz) {
  CheckGrid(spectrum);
  return MeanSquareUnchecked(spectrum, f_lo_hz, f_hi_hz);
}

double Rms(const Spectrum& spectrum, double f_lo_hz, double f_hi_hz) {
  return std::sqrt(MeanSquare(spectrum, f_lo_hz, f_hi_hz));
}

std::vector<BandRms> ThirdOctaveRms(const Spectrum& spectrum, double first_center_hz,
                                    double last_center_hz) {
  RAILOPT_CHECK(
      first_center_hz > 0.0 && first_center_hz <= last_center_hz && std::isfinite(last_center_hz),
      "ThirdOctaveRms: need 0 < first_center_hz <= last_center_hz < inf");
  CheckGrid(spectrum);
  // Band index n: fc = 10^(n/10). The tolerance admits nominal limits.
  const int n_first =
      static_cast<int>(std::ceil(10.0 * std::log10(first_center_hz * (1.0 - kCenterTolerance))));
  const int n_last =
      static_cast<int>(std::floor(10.0 * std::log10(last_center_hz * (1.0 + kCenterTolerance))));
  std::vector<BandRms> bands;
  for (int n = n_first; n <= n_last; ++n) {
    BandRms band;
    band.center_hz = std::pow(10.0, n / 10.0);
    band.lower_hz = band.center_hz / kHalfBandRatio;
    band.upper_hz = band.center_hz * kHalfBandRatio;
    band.rms = std::sqrt(MeanSquareUnchecked(spectrum, band.lower_hz, band.upper_hz));
    bands.push_back(band);
  }
  return bands;
}

double NominalThirdOctaveCenterHz(double center_hz) {
  RAILOPT_CHECK(center_hz > 0.0 && std::isfinite(center_hz),
                "NominalThirdOctaveCenterHz: centre must be finite and > 0");
  // ISO 266 / IEC 61260-1 preferred numbers (R10 series) for one decade.
  static constexpr std::array<double, 10> kR10 = {1.0,  1.25, 1.6, 2.0, 2.5,
                                                  3.15, 4.0,  5.0, 6.3, 8.0};
  const int n = static_cast<int>(std::lround(10.0 * std::log10(center_hz)));
  const int decade = (n >= 0) ? n / 10 : -((-n + 9) / 10);
  const int m = n - 10 * decade;  // 0..9
  return kR10[static_cast<size_t>(m)] * std::pow(10.0, decade);
}

}  // namespace railopt::ride
