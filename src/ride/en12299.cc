#include <railopt/ride/en12299.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/ride/iso2631.h>

namespace railopt::ride {
namespace {

// EN 12299:2009 eq (simplified method): N_MV = 6 sqrt(sum of squared P95s).
constexpr double kNmvScale = 6.0;

// log Gamma(a) for a > 0 by the Lanczos approximation (g = 7, n = 9; relative
// error ~1e-15). Own implementation because std::lgamma writes the global
// signgam and evaluations run on several threads.
double LogGamma(double a) {
  static constexpr std::array<double, 9> kC = {
      0.99999999999980993,  676.5203681218851,     -1259.1392167224028,
      771.32342877765313,   -176.61502916214059,   12.507343278686905,
      -0.13857109526572012, 9.9843695780195716e-6, 1.5056327351493116e-7};
  if (a < 0.5) return LogGamma(a + 1.0) - std::log(a);  // Gamma(a) = Gamma(a+1)/a
  const double x = a - 1.0;
  double sum = kC[0];
  for (size_t i = 1; i < kC.size(); ++i) sum += kC[i] / (x + static_cast<double>(i));
  const double t = x + 7.5;
  return 0.5 * std::log(2.0 * std::numbers::pi) + (x + 0.5) * std::log(t) - t + std::log(sum);
}

// Regularised lower incomplete gamma P(a, x), a > 0, x >= 0: series for
// x < a + 1, Lentz continued fraction for Q = 1 - P otherwise.
double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefactor = -x + a * std::log(x) - LogGamma(a);
  constexpr double kEps = 1e-16;
  constexpr int kMaxIterations = 100000;
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < kMaxIterations; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * kEps) break;
    }
    return sum * std::exp(log_prefactor);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return 1.0 - std::exp(log_prefactor) * h;
}

// Standard normal quantile (Acklam's rational approximation, |rel err| < 1.2e-9),
// only used for the Wilson-Hilferty starting bracket and very large nu.
double NormalQuantile(double p) {
  static constexpr std::array<double, 6> a = {-3.969683028665376e+01, 2.209460984245205e+02,
                                              -2.759285104469687e+02, 1.383577518672690e+02,
                                              -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr std::array<double, 5> b = {-5.447609879822406e+01, 1.615858368580409e+02,
                                              -1.556989798598866e+02, 6.680131188771972e+01,
                                              -1.328068155288572e+01};
  static constexpr std::array<double, 6> c = {-7.784894002430293e-03, -3.223964580411365e-01,
                                              -2.400758277161838e+00, -2.549732539343734e+00,
                                              4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr std::array<double, 4> d = {7.784695709041462e-03, 3.224671290700398e-01,
                                              2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - kLow) return -NormalQuantile(1.0 - p);
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Wilson-Hilferty: chi^2_{nu,p} ~ nu (1 - 2/(9 nu) + z sqrt(2/(9 nu)))^3.
double WilsonHilferty(double nu, double p) {
  const double k = 2.0 / (9.0 * nu);
  const double cube = 1.0 - k + NormalQuantile(p) * std::sqrt(k);
  return nu * std::max(cube, 0.0) * std::max(cube, 0.0) * std::max(cube, 0.0);
}

}  // namespace

bool En12299Options::IsValid(std::string* error) const {
  std::ostringstream m;
  if (!(window_s > 0.0) || !std::isfinite(window_s)) {
    m << "window_s = " << window_s << " must be finite and > 0";
  } else if (!(percentile > 0.0 && percentile < 1.0)) {
    m << "percentile = " << percentile << " must lie in (0, 1)";
  } else {
    return true;
  }
  if (error != nullptr) *error = m.str();
  return false;
}

double ChiSquareQuantile(double nu, double p) {
  RAILOPT_CHECK(nu > 0.0 && std::isfinite(nu), "ChiSquareQuantile: nu must be finite and > 0");
  RAILOPT_CHECK(p > 0.0 && p < 1.0, "ChiSquareQuantile: p must lie in (0, 1)");
  // Beyond nu = 1e5 Wilson-Hilferty is exact to < 1e-9 relative and the series
  // would need ~sqrt(nu) terms per evaluation.
  if (nu > 1e5) return WilsonHilferty(nu, p);
  const double a = 0.5 * nu;
  auto cdf = [a](double x) { return RegularizedGammaP(a, 0.5 * x); };
  // Bracket around the Wilson-Hilferty estimate, widening until it holds.
  const double guess = std::max(WilsonHilferty(nu, p), 1e-300);
  double lo = 0.5 * guess;
  double hi = 2.0 * guess;
  while (cdf(lo) > p && lo > 1e-300) lo *= 0.25;
  while (cdf(hi) < p) hi *= 4.0;
  // Safeguarded Newton on cdf(x) = p from the Wilson-Hilferty estimate (the
  // density is known in closed form: a few steps instead of ~50 bisections, as
  // this runs twice in every vehicle evaluation); a step leaving the bracket
  // bisects instead.
  const double log_norm = a * std::log(2.0) + LogGamma(a);
  double x = std::clamp(guess, lo, hi);
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double f = cdf(x) - p;
    if (f == 0.0) return x;
    (f < 0.0 ? lo : hi) = x;
    const double density = std::exp((a - 1.0) * std::log(x) - 0.5 * x - log_norm);
    const double step = f / density;
    const double next = x - step;
    const bool newton = density > 0.0 && std::isfinite(next) && next > lo && next < hi;
    x = newton ? next : 0.5 * (lo + hi);
    if (newton && std::abs(step) <= 1e-15 * x) return x;
  }
  return x;
}

double PercentileOfWindowRms(const Spectrum& spectrum, const En12299Options& options) {
  std::string error;
  RAILOPT_CHECK(options.IsValid(&error), "En12299Options: " + error);
  const double mean_square = MeanSquare(spectrum);
  if (!(mean_square > 0.0)) return std::sqrt(mean_square);  // 0, or NaN propagated
  if (options.p95 == P95Estimate::kLongTermRms) return std::sqrt(mean_square);
  // Statistical bandwidth B_e = (int S df)^2 / int S^2 df (Bendat & Piersol
  // eq 8.52 with the trapezoid rule on the grid).
  Spectrum squared;
  squared.frequency_hz = spectrum.frequency_hz;
  squared.psd.resize(spectrum.psd.size());
  for (size_t i = 0; i < spectrum.psd.size(); ++i)
    squared.psd[i] = spectrum.psd[i] * spectrum.psd[i];
  const double b_e = mean_square * mean_square / MeanSquare(squared);
  // nu = 2 B_e T degrees of freedom: var(ms_T)/sigma^4 = 1/(B_e T) = 2/nu.
  const double nu = 2.0 * b_e * options.window_s;
  return std::sqrt(mean_square * ChiSquareQuantile(nu, options.percentile) / nu);
}

double En12299Nmv(const Spectrum* ax, const Spectrum* ay, const Spectrum* az) {
  return En12299Nmv(ax, ay, az, En12299Options{});
}

double En12299Nmv(const Spectrum* ax, const Spectrum* ay, const Spectrum* az,
                  const En12299Options& options) {
  // (in/s^2)^2/Hz -> (m/s^2)^2/Hz: EN 12299 works in m/s^2.
  const double m_per_in = units::FromInternal(1.0, "m");
  auto p95_squared = [&](const Spectrum* s, Weighting w) {
    if (s == nullptr) return 0.0;
    Spectrum weighted = WeightedSpectrum(*s, w);
    for (double& v : weighted.psd) v *= m_per_in * m_per_in;
    const double p95 = PercentileOfWindowRms(weighted, options);
    return p95 * p95;
  };
  const double sum = p95_squared(ax, Weighting::kWd) + p95_squared(ay, Weighting::kWd) +
                     p95_squared(az, Weighting::kWb);
  return kNmvScale * std::sqrt(sum);
}

std::vector<double> WindowRms(const std::vector<double>& samples, double sample_rate_hz,
                              double window_s) {
  RAILOPT_CHECK(sample_rate_hz > 0.0 && window_s > 0.0,
                "WindowRms: sample rate and window must be > 0");
  const auto n = static_cast<size_t>(std::llround(sample_rate_hz * window_s));
  RAILOPT_CHECK(n >= 1, "WindowRms: window shorter than one sample");
  std::vector<double> out;
  for (size_t start = 0; start + n <= samples.size(); start += n) {
    double sum = 0.0;
    for (size_t i = start; i < start + n; ++i) sum += samples[i] * samples[i];
    out.push_back(std::sqrt(sum / static_cast<double>(n)));
  }
  return out;
}

double Percentile(std::vector<double> values, double p) {
  RAILOPT_CHECK(!values.empty(), "Percentile: no values");
  RAILOPT_CHECK(p >= 0.0 && p <= 1.0, "Percentile: p must lie in [0, 1]");
  std::sort(values.begin(), values.end());
  const double h = p * static_cast<double>(values.size() - 1);
  const auto i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= values.size()) return values.back();
  return values[i] + (h - static_cast<double>(i)) * (values[i + 1] - values[i]);
}

}  // namespace railopt::ride
