// Welch PSD estimates of ride-test time histories, with equivalent degrees of
// freedom and chi-square confidence bands, and rms per channel and per 1/3 octave.
//
// Method (Welch 1967; Percival & Walden 1993, sec 6.17; docs/signal.md "Welch"):
//  - segment length N = round(fs / resolution_hz): the bin spacing fs/N is the
//    "resolution" in the thesis' sense (HP analyzer line spacing, 0.2 Hz);
//  - segments start every S = N - round(overlap * N) samples; as many as fit (or
//    max_segments, the first ones);
//  - each segment is detrended (mean by default), multiplied by the window w_t,
//    transformed (FFTW) and its periodogram
//        P_k = c_k |sum_t w_t x_t exp(-2 pi i k t / N)|^2 / (fs sum_t w_t^2),
//    c_k = 2 except 1 at k = 0 and at k = N/2 (even N): one-sided, per Hz, with the
//    window power correction sum w^2, so that sum_k P_k fs/N = the window-weighted
//    mean square of the segment (Parseval) and white noise of variance s^2 gives
//    P = 2 s^2 / fs;
//  - the estimate is the mean of the K periodograms.
// The thesis (sec 2.3) averaged 20 statistically independent samples at 0.2 Hz:
// WelchOptions::Thesis().
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <railopt/ride/spectrum.h>
#include <railopt/signal/time_history.h>

namespace railopt::signal {

class RealFft;

enum class Window {
  kHann,         // periodic (DFT-even) Hann 0.5 (1 - cos(2 pi t / N)): default
  kHamming,      // periodic Hamming 0.54 - 0.46 cos(2 pi t / N)
  kRectangular,  // no taper (leaks; for tests and comparisons)
};
enum class Detrend {
  kNone,
  kMean,    // subtract each segment's mean (default; the analyzer's AC coupling)
  kLinear,  // subtract each segment's least-squares straight line
};
const char* ToString(Window window);
const char* ToString(Detrend detrend);

// w_t, t = 0..n-1.
std::vector<double> WindowValues(Window window, int n);

struct WelchOptions {
  // Requested bin spacing, Hz (> 0). The segment length is round(fs / resolution_hz)
  // samples; the achieved spacing fs/N is WelchPlan::resolution_hz.
  double resolution_hz = 0.2;
  Window window = Window::kHann;
  // Fraction of a segment shared with the next, in [0, 0.9]. 50 % is the usual
  // choice for Hann: it recovers most of the variance the taper throws away.
  double overlap = 0.5;
  Detrend detrend = Detrend::kMean;
  // Fewest segments accepted (a shorter record is a UserError naming the file).
  int min_segments = 1;
  // Most segments used, from the start of the record; 0: all that fit.
  int max_segments = 0;

  bool IsValid(std::string* error) const;
  // The thesis' processing: 0.2 Hz, exactly 20 non-overlapping (independent)
  // Hann segments, i.e. 100 s of record.
  static WelchOptions Thesis();
};

// What PlanWelch decided for a record.
struct WelchPlan {
  double sample_rate_hz = 0.0;  // Hz
  int segment_length = 0;       // N, samples
  int step = 0;                 // S, samples between segment starts
  int segments = 0;             // K
  double resolution_hz = 0.0;   // fs / N, Hz (bin spacing)
  // Equivalent noise bandwidth of the window, fs sum w^2 / (sum w)^2, Hz (Hann:
  // 1.5 bins): the bandwidth a bin's power is averaged over.
  double noise_bandwidth_hz = 0.0;
  // Degrees of freedom of an interior bin (EquivalentDegreesOfFreedom).
  double edof = 0.0;
  size_t samples_used = 0;  // (K - 1) S + N
};

// Equivalent degrees of freedom of a Welch estimate of K segments of the window w
// started every `step` samples (Welch 1967 eq 11; Percival & Walden eq 292b):
//   nu = 2 K / (1 + 2 sum_{m=1}^{K-1} (1 - m/K) rho(m)^2),
//   rho(m) = sum_t w_t w_{t+mS} / sum_t w_t^2,
// for a Gaussian process whose spectrum is smooth over a bin. nu = 2K for
// non-overlapping segments; Hann at 50 % gives 36 K^2 / (19 K - 1) for large N.
double EquivalentDegreesOfFreedom(std::span<const double> window, int step, int segments);

// Plans the estimate of a record of `samples` samples at sample_rate_hz (> 0).
// Throws UserError naming `source` when options are invalid or the record is too
// short for the resolution (fewer than min_segments segments).
WelchPlan PlanWelch(double sample_rate_hz, size_t samples, const WelchOptions& options,
                    const std::string& source = "");

// One-sided PSD on the bins k = 0..N/2 of a Welch plan.
struct PsdEstimate {
  std::string name;                  // channel ("front_accel_g"), may be empty
  std::string unit;                  // channel unit; psd is in unit^2/Hz
  std::vector<double> frequency_hz;  // k fs / N, Hz
  std::vector<double> psd;           // unit^2/Hz
  // Degrees of freedom of each bin: plan.edof, halved at k = 0 and k = N/2 (those
  // periodogram values are chi-square with 1, not 2, dof per segment).
  std::vector<double> edof;
  // The lowest bin free of the detrending bias: removing each segment's mean (or
  // line) before a tapered window also removes the window's own leakage into bins
  // 1 (Hann, Hamming: their spectra are non-zero there), so those bins are biased
  // LOW; measured (AR(1) noise, Hann, mean): bin 1 reads 0.82 of the truth and its
  // 95 % band covers 80 %; bins >= 2 are within 1 %. 1 without detrending, 1 for
  // rectangular + mean, 2 for Hann/Hamming with mean or line, 3 for rectangular +
  // line. Fits and bands should use frequency_hz[first_reliable_bin] and above.
  int first_reliable_bin = 1;
  WelchPlan plan;

  ride::Spectrum ToSpectrum() const { return ride::Spectrum{frequency_hz, psd}; }
};

// A Welch estimator for one sample rate, record length and options: the plan and
// the FFT of length N are made once and reused for every channel or run of that
// length. Estimate() is const and thread-safe (see signal/fft.h).
class WelchEstimator {
 public:
  // Throws UserError as PlanWelch does.
  WelchEstimator(double sample_rate_hz, size_t samples, const WelchOptions& options,
                 const std::string& source = "");
  ~WelchEstimator();

  const WelchPlan& plan() const { return plan_; }
  const WelchOptions& options() const { return options_; }

  // The estimate of x; x.size() >= plan().samples_used (checked; samples after the
  // last segment are not used). Values are finite if x is (a non-finite sample
  // gives non-finite bins).
  PsdEstimate Estimate(std::span<const double> x) const;

 private:
  WelchOptions options_;
  WelchPlan plan_;
  std::vector<double> window_;
  double window_power_ = 0.0;  // sum w^2
  std::shared_ptr<const RealFft> fft_;
};

// Every channel of a time history (in the channel's unit), one plan for all.
std::vector<PsdEstimate> WelchPsd(const TimeHistory& history, const WelchOptions& options);

// Chi-square interval of a PSD with nu degrees of freedom at confidence `level`:
// the true S lies in [lower * S_hat, upper * S_hat] with probability `level`, where
// lower = nu / chi2_{nu}((1 + level) / 2) and upper = nu / chi2_{nu}((1 - level) / 2)
// (Bendat & Piersol eq 8.159). nu > 0, level in (0, 1).
std::pair<double, double> ChiSquareIntervalFactors(double nu, double level);

struct ConfidenceBand {
  double level = 0.95;
  std::vector<double> lower;  // unit^2/Hz
  std::vector<double> upper;  // unit^2/Hz
};
// The band of each bin of `estimate` from its edof.
ConfidenceBand ChiSquareBand(const PsdEstimate& estimate, double level = 0.95);
// The band of values psd with degrees of freedom edof (same size, or edof of size 1
// for all bins), e.g. for a MeasuredPsd.
ConfidenceBand ChiSquareBand(std::span<const double> psd, std::span<const double> edof,
                             double level = 0.95);

struct RmsOptions {
  // Band of the total rms, Hz (clipped to the bins). Default: the whole estimate.
  double lower_hz = 0.0;
  double upper_hz = std::numeric_limits<double>::infinity();
  // 1/3-octave bands, nominal centres (ride::ThirdOctaveRms). Default 0.5-80 Hz,
  // the ISO 2631 range; bands above Nyquist are dropped.
  double first_center_hz = 0.5;
  double last_center_hz = 80.0;
  bool IsValid(std::string* error) const;
};
struct RmsSummary {
  double rms = 0.0;  // channel unit, over [lower_hz, upper_hz]
  std::vector<ride::BandRms> third_octave;
};
// rms of the estimate (trapezoid rule on the bins, ride::Rms) and per 1/3 octave.
RmsSummary SummarizeRms(const PsdEstimate& estimate, const RmsOptions& options = {});

// rms of x after removing its mean (kMean) or straight line (kLinear) over the whole
// record: the time-domain figure to compare with SummarizeRms (Parseval).
double TimeDomainRms(std::span<const double> x, Detrend detrend = Detrend::kMean);

}  // namespace railopt::signal
