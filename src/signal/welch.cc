#include <railopt/signal/welch.h>

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <railopt/core/format.h>
#include <railopt/signal/fft.h>

namespace railopt::signal {
namespace {

// Removes the mean or the least-squares line of x in place.
void RemoveTrend(std::span<double> x, Detrend detrend) {
  const size_t n = x.size();
  if (detrend == Detrend::kNone || n == 0) return;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  if (detrend == Detrend::kMean || n < 2) {
    for (double& v : x) v -= mean;
    return;
  }
  // Line a + b (t - tc) with tc the mid index: the two normal equations decouple.
  const double tc = 0.5 * static_cast<double>(n - 1);
  double sxy = 0.0;
  double sxx = 0.0;
  for (size_t t = 0; t < n; ++t) {
    const double dt = static_cast<double>(t) - tc;
    sxy += dt * x[t];
    sxx += dt * dt;
  }
  const double slope = sxy / sxx;
  for (size_t t = 0; t < n; ++t) x[t] -= mean + slope * (static_cast<double>(t) - tc);
}

}  // namespace

const char* ToString(Window window) {
  switch (window) {
    case Window::kHann:
      return "hann";
    case Window::kHamming:
      return "hamming";
    case Window::kRectangular:
      return "rectangular";
  }
  return "?";
}

const char* ToString(Detrend detrend) {
  switch (detrend) {
    case Detrend::kNone:
      return "none";
    case Detrend::kMean:
      return "mean";
    case Detrend::kLinear:
      return "linear";
  }
  return "?";
}

std::vector<double> WindowValues(Window window, int n) {
  RAILOPT_CHECK(n >= 1, "window length");
  std::vector<double> w(static_cast<size_t>(n), 1.0);
  for (int t = 0; t < n; ++t) {
    const double c = std::cos(2.0 * std::numbers::pi * t / n);
    switch (window) {
      case Window::kHann:
        w[static_cast<size_t>(t)] = 0.5 * (1.0 - c);
        break;
      case Window::kHamming:
        w[static_cast<size_t>(t)] = 0.54 - 0.46 * c;
        break;
      case Window::kRectangular:
        break;
    }
  }
  return w;
}

bool WelchOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(resolution_hz > 0.0 && std::isfinite(resolution_hz))) {
    return fail("resolution_hz must be > 0");
  }
  if (!(overlap >= 0.0 && overlap <= 0.9)) return fail("overlap must be in [0, 0.9]");
  if (min_segments < 1) return fail("min_segments must be >= 1");
  if (max_segments < 0) return fail("max_segments must be >= 0 (0: all)");
  if (max_segments > 0 && max_segments < min_segments) {
    return fail("max_segments must be 0 or >= min_segments");
  }
  return true;
}

WelchOptions WelchOptions::Thesis() {
  WelchOptions options;
  options.resolution_hz = 0.2;  // sec 2.3: "a resolution of 0.20 Hz"
  options.overlap = 0.0;        // "20 statistically-independent samples"
  options.min_segments = 20;
  options.max_segments = 20;
  return options;
}

double EquivalentDegreesOfFreedom(std::span<const double> window, int step, int segments) {
  RAILOPT_CHECK(!window.empty() && step >= 1 && segments >= 1, "EDOF arguments");
  const size_t n = window.size();
  double power = 0.0;
  for (double w : window) power += w * w;
  double sum = 0.0;
  for (int m = 1; m < segments; ++m) {
    const size_t shift = static_cast<size_t>(m) * static_cast<size_t>(step);
    if (shift >= n) break;
    double overlap = 0.0;
    for (size_t t = 0; t + shift < n; ++t) overlap += window[t] * window[t + shift];
    const double rho = overlap / power;
    sum += (1.0 - static_cast<double>(m) / segments) * rho * rho;
  }
  return 2.0 * segments / (1.0 + 2.0 * sum);
}

WelchPlan PlanWelch(double sample_rate_hz, size_t samples, const WelchOptions& options,
                    const std::string& source) {
  std::string error;
  if (!options.IsValid(&error)) throw UserError(SourceLocation{source, 0}, "", error);
  if (!(sample_rate_hz > 0.0 && std::isfinite(sample_rate_hz))) {
    throw UserError(SourceLocation{source, 0}, "", "sample rate must be > 0");
  }
  const double exact_length = sample_rate_hz / options.resolution_hz;
  if (exact_length < 4.0) {
    throw UserError(SourceLocation{source, 0}, "",
                    "resolution " + FormatNumber(options.resolution_hz) + " Hz is too coarse for " +
                        FormatNumber(sample_rate_hz) + " Hz sampling (segments under 4 samples)");
  }
  WelchPlan plan;
  plan.sample_rate_hz = sample_rate_hz;
  plan.segment_length = static_cast<int>(std::lround(exact_length));
  const int n = plan.segment_length;
  plan.step = std::max(1, n - static_cast<int>(std::lround(options.overlap * n)));
  const size_t needed =
      static_cast<size_t>(options.min_segments - 1) * static_cast<size_t>(plan.step) +
      static_cast<size_t>(n);
  if (samples < needed) {
    throw UserError(SourceLocation{source, 0}, "",
                    "record too short for the requested resolution: " + std::to_string(samples) +
                        " samples (" + FormatNumber(static_cast<double>(samples) / sample_rate_hz) +
                        " s) at " + FormatNumber(sample_rate_hz) + " Hz, but " +
                        std::to_string(options.min_segments) + " segment(s) of " +
                        std::to_string(n) + " samples for " + FormatNumber(options.resolution_hz) +
                        " Hz with " + FormatNumber(100.0 * options.overlap) + " % overlap need " +
                        std::to_string(needed) + " samples (" +
                        FormatNumber(static_cast<double>(needed) / sample_rate_hz) + " s)");
  }
  plan.segments =
      static_cast<int>((samples - static_cast<size_t>(n)) / static_cast<size_t>(plan.step)) + 1;
  if (options.max_segments > 0) plan.segments = std::min(plan.segments, options.max_segments);
  plan.samples_used = static_cast<size_t>(plan.segments - 1) * static_cast<size_t>(plan.step) +
                      static_cast<size_t>(n);
  plan.resolution_hz = sample_rate_hz / n;
  const std::vector<double> w = WindowValues(options.window, n);
  double sum = 0.0;
  double power = 0.0;
  for (double v : w) {
    sum += v;
    power += v * v;
  }
  plan.noise_bandwidth_hz = sample_rate_hz * power / (sum * sum);
  plan.edof = EquivalentDegreesOfFreedom(w, plan.step, plan.segments);
  return plan;
}

WelchEstimator::WelchEstimator(double sample_rate_hz, size_t samples, const WelchOptions& options,
                               const std::string& source)
    : options_(options), plan_(PlanWelch(sample_rate_hz, samples, options, source)) {
  window_ = WindowValues(options_.window, plan_.segment_length);
  for (double v : window_) window_power_ += v * v;
  fft_ = RealFft::Get(plan_.segment_length);
}

WelchEstimator::~WelchEstimator() = default;

PsdEstimate WelchEstimator::Estimate(std::span<const double> x) const {
  const size_t n = static_cast<size_t>(plan_.segment_length);
  RAILOPT_CHECK(x.size() >= plan_.samples_used, "Welch input shorter than its plan");
  const size_t bins = n / 2 + 1;
  PsdEstimate out;
  out.plan = plan_;
  out.frequency_hz.resize(bins);
  out.psd.assign(bins, 0.0);
  out.edof.assign(bins, plan_.edof);
  out.edof[0] *= 0.5;
  if (n % 2 == 0) out.edof[bins - 1] *= 0.5;
  for (size_t k = 0; k < bins; ++k) {
    out.frequency_hz[k] = static_cast<double>(k) * plan_.resolution_hz;
  }
  const bool tapered = options_.window != Window::kRectangular;
  switch (options_.detrend) {
    case Detrend::kNone:
      out.first_reliable_bin = 1;
      break;
    case Detrend::kMean:
      out.first_reliable_bin = tapered ? 2 : 1;
      break;
    case Detrend::kLinear:
      out.first_reliable_bin = tapered ? 2 : 3;
      break;
  }

  std::vector<double> segment(n);
  for (int s = 0; s < plan_.segments; ++s) {
    const size_t start = static_cast<size_t>(s) * static_cast<size_t>(plan_.step);
    std::copy(x.begin() + static_cast<long>(start), x.begin() + static_cast<long>(start + n),
              segment.begin());
    RemoveTrend(segment, options_.detrend);
    for (size_t t = 0; t < n; ++t) segment[t] *= window_[t];
    const std::vector<std::complex<double>> spectrum = fft_->Forward(segment);
    for (size_t k = 0; k < bins; ++k) out.psd[k] += std::norm(spectrum[k]);
  }
  // One-sided density with the window power correction (see header).
  const double scale = 1.0 / (plan_.sample_rate_hz * window_power_ * plan_.segments);
  for (size_t k = 0; k < bins; ++k) {
    const bool single = k == 0 || (n % 2 == 0 && k == bins - 1);
    out.psd[k] *= (single ? 1.0 : 2.0) * scale;
  }
  return out;
}

std::vector<PsdEstimate> WelchPsd(const TimeHistory& history, const WelchOptions& options) {
  const WelchEstimator estimator(history.sample_rate_hz, history.size(), options, history.source);
  std::vector<PsdEstimate> out;
  out.reserve(history.channels.size());
  for (const Channel& channel : history.channels) {
    PsdEstimate estimate = estimator.Estimate(channel.values);
    estimate.name = channel.column.name;
    estimate.unit = channel.column.unit;
    out.push_back(std::move(estimate));
  }
  return out;
}

std::pair<double, double> ChiSquareIntervalFactors(double nu, double level) {
  RAILOPT_CHECK(nu > 0.0 && std::isfinite(nu), "degrees of freedom must be > 0");
  RAILOPT_CHECK(level > 0.0 && level < 1.0, "confidence level must be in (0, 1)");
  const boost::math::chi_squared distribution(nu);
  const double upper_quantile = boost::math::quantile(distribution, 0.5 * (1.0 + level));
  const double lower_quantile = boost::math::quantile(distribution, 0.5 * (1.0 - level));
  return {nu / upper_quantile, nu / lower_quantile};
}

ConfidenceBand ChiSquareBand(const PsdEstimate& estimate, double level) {
  return ChiSquareBand(estimate.psd, estimate.edof, level);
}

ConfidenceBand ChiSquareBand(std::span<const double> psd, std::span<const double> edof,
                             double level) {
  RAILOPT_CHECK(edof.size() == psd.size() || edof.size() == 1, "one edof per bin, or one");
  ConfidenceBand band;
  band.level = level;
  band.lower.resize(psd.size());
  band.upper.resize(psd.size());
  double last_nu = -1.0;
  std::pair<double, double> factors{0.0, 0.0};
  for (size_t k = 0; k < psd.size(); ++k) {
    const double nu = edof.size() == 1 ? edof[0] : edof[k];
    if (nu != last_nu) {  // quantiles are costly; edof is constant but for 2 bins
      factors = ChiSquareIntervalFactors(nu, level);
      last_nu = nu;
    }
    band.lower[k] = factors.first * psd[k];
    band.upper[k] = factors.second * psd[k];
  }
  return band;
}

bool RmsOptions::IsValid(std::string* error) const {
  if (!(lower_hz >= 0.0 && upper_hz > lower_hz)) {
    if (error) *error = "rms band must have 0 <= lower_hz < upper_hz";
    return false;
  }
  if (!(first_center_hz > 0.0 && last_center_hz >= first_center_hz)) {
    if (error) *error = "1/3-octave centres must have 0 < first_center_hz <= last_center_hz";
    return false;
  }
  return true;
}

RmsSummary SummarizeRms(const PsdEstimate& estimate, const RmsOptions& options) {
  std::string error;
  RAILOPT_CHECK(options.IsValid(&error), error);
  const ride::Spectrum spectrum = estimate.ToSpectrum();
  RmsSummary summary;
  summary.rms = ride::Rms(spectrum, options.lower_hz, options.upper_hz);
  const double nyquist = estimate.frequency_hz.empty() ? 0.0 : estimate.frequency_hz.back();
  for (const ride::BandRms& band :
       ride::ThirdOctaveRms(spectrum, options.first_center_hz, options.last_center_hz)) {
    if (band.upper_hz <= nyquist) summary.third_octave.push_back(band);
  }
  return summary;
}

double TimeDomainRms(std::span<const double> x, Detrend detrend) {
  if (x.empty()) return 0.0;
  std::vector<double> y(x.begin(), x.end());
  RemoveTrend(y, detrend);
  double sum = 0.0;
  for (double v : y) sum += v * v;
  return std::sqrt(sum / static_cast<double>(y.size()));
}

}  // namespace railopt::signal
