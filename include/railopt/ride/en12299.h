// EN 12299:2009 simplified mean comfort N_MV from acceleration spectra, and the
// statistics of 5 s rms values it needs. Derivation: docs/ride-indices.md.
#pragma once

#include <string>
#include <vector>

#include <railopt/ride/spectrum.h>

namespace railopt::ride {

// How the 95th percentile of the 5 s rms values is estimated from a spectrum.
enum class P95Estimate {
  // The 5 s mean square of a stationary Gaussian signal is ~ sigma^2 chi^2_nu / nu
  // with nu = 2 B_e T, B_e = (int S)^2 / int S^2 the statistical bandwidth of
  // the weighted spectrum (Bendat & Piersol, Random Data, ch. 8): P95 =
  // sigma sqrt(chi^2_{nu,0.95} / nu). Default: the 5 s window is fixed by the
  // standard, so the spread does not vanish for long records.
  kChiSquare,
  // P95 = long-term weighted rms sigma: ignores the scatter of 5 s values (lower
  // bound; what papers that quote "N_MV from the rms" compute).
  kLongTermRms,
};

struct En12299Options {
  P95Estimate p95 = P95Estimate::kChiSquare;  // see P95Estimate
  double window_s = 5.0;                      // s, EN 12299 rms block length; > 0
  double percentile = 0.95;                   // EN 12299 uses the 95th percentile; (0, 1)
  bool IsValid(std::string* error) const;
};

// 95th percentile of the window_s rms values of a stationary Gaussian signal
// with one-sided spectrum `spectrum` (any unit; result in that unit), by
// options.p95. Returns 0 for a zero spectrum.
double PercentileOfWindowRms(const Spectrum& spectrum, const En12299Options& options = {});

// EN 12299 simplified mean comfort
//   N_MV = 6 sqrt((a_XP95^Wd)^2 + (a_YP95^Wd)^2 + (a_ZP95^Wb)^2)
// a in m/s^2, P95 of the 5 s rms of the Wd- (x, y) and Wb- (z) weighted
// floor accelerations. Inputs are spectra of acceleration in (in/s^2)^2/Hz (the
// internal unit); a null pointer is a direction without vibration. Output
// dimensionless (N_MV < 1 very comfortable, 1-2 comfortable, 2-4 medium,
// 4-5 uncomfortable, > 5 very uncomfortable).
double En12299Nmv(const Spectrum* ax, const Spectrum* ay, const Spectrum* az);
double En12299Nmv(const Spectrum* ax, const Spectrum* ay, const Spectrum* az,
                  const En12299Options& options);

// Time-domain helpers (for measured or simulated records).
// rms of each consecutive, non-overlapping block of window_s seconds of
// `samples` taken at sample_rate_hz (an incomplete last block is dropped, as
// EN 12299 evaluates whole 5 s blocks). Requires sample_rate_hz > 0 and a
// window of at least one sample (checked).
std::vector<double> WindowRms(const std::vector<double>& samples, double sample_rate_hz,
                              double window_s);
// The p-quantile (0 <= p <= 1) of `values` by linear interpolation between order
// statistics (type 7 of Hyndman & Fan). Requires a non-empty vector (checked).
double Percentile(std::vector<double> values, double p);

// The p-quantile x of chi^2_nu, P(chi^2_nu <= x) = p, for real nu > 0 and 0 < p < 1
// (checked). Exact to ~1e-12 relative (regularised incomplete gamma, bisection).
double ChiSquareQuantile(double nu, double p);

}  // namespace railopt::ride
