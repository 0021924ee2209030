#include <railopt/signal/welch.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.h"
#include <railopt/core/units.h>

namespace railopt::signal {
namespace {

using units::kPi;

std::vector<double> WhiteNoise(size_t n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

TEST(WelchTest, PlanFollowsTheResolutionAndOverlap) {
  WelchOptions options;  // 0.2 Hz, Hann, 50 %
  const WelchPlan plan = PlanWelch(200.0, 40000, options, "run.csv");
  EXPECT_EQ(plan.segment_length, 1000);
  EXPECT_EQ(plan.step, 500);
  EXPECT_EQ(plan.segments, 79);
  EXPECT_DOUBLE_EQ(plan.resolution_hz, 0.2);
  EXPECT_EQ(plan.samples_used, 40000u);
  EXPECT_NEAR(plan.noise_bandwidth_hz, 1.5 * 0.2, 1e-12);  // Hann ENBW 1.5 bins
  // The thesis: 20 independent segments at 0.2 Hz, i.e. exactly 100 s, chi-square 40.
  const WelchPlan thesis = PlanWelch(200.0, 25000, WelchOptions::Thesis(), "run.csv");
  EXPECT_EQ(thesis.segments, 20);
  EXPECT_EQ(thesis.step, 1000);
  EXPECT_NEAR(thesis.edof, 40.0, 1e-12);
  EXPECT_EQ(thesis.samples_used, 20000u);
}

TEST(WelchTest, TooShortForTheResolutionNamesTheFile) {
  try {
    PlanWelch(200.0, 19999, WelchOptions::Thesis(), "ride-80mph.csv");
    ADD_FAILURE() << "no error";
  } catch (const UserError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("ride-80mph.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("too short for the requested resolution"), std::string::npos) << what;
    EXPECT_NE(what.find("20 segment(s) of 1000 samples for 0.2 Hz"), std::string::npos) << what;
    EXPECT_NE(what.find("need 20000 samples (100 s)"), std::string::npos) << what;
  }
  EXPECT_THROW(PlanWelch(200.0, 999, WelchOptions{}, "x.csv"), UserError);
  EXPECT_NO_THROW(PlanWelch(200.0, 1000, WelchOptions{}, "x.csv"));
  WelchOptions bad;
  bad.overlap = 0.95;
  EXPECT_THROW(PlanWelch(200.0, 100000, bad, "x.csv"), UserError);
  bad = WelchOptions{};
  bad.resolution_hz = 60.0;  // 3.3 samples per segment
  EXPECT_THROW(PlanWelch(200.0, 100000, bad, "x.csv"), UserError);
}

TEST(WelchTest, EquivalentDegreesOfFreedomMatchesTheClosedForms) {
  // Non-overlapping segments: 2K exactly.
  EXPECT_NEAR(EquivalentDegreesOfFreedom(WindowValues(Window::kHann, 1000), 1000, 20), 40.0, 1e-12);
  // Periodic Hann at 50 %: rho(1) = 1/6 exactly, rho(2) = 0, so nu = 36 K^2 / (19 K - 1)
  // (Welch 1967; Percival & Walden Table 6.17 for the Hanning data taper).
  for (int k : {1, 2, 10, 79}) {
    const double expected = 36.0 * k * k / (19.0 * k - 1.0);
    EXPECT_NEAR(EquivalentDegreesOfFreedom(WindowValues(Window::kHann, 1000), 500, k), expected,
                1e-9 * expected)
        << k;
  }
  // Rectangular at 50 %: rho(1) = 1/2, nu = 2K / (1 + (1 - 1/K) / 2).
  EXPECT_NEAR(EquivalentDegreesOfFreedom(WindowValues(Window::kRectangular, 100), 50, 10),
              20.0 / (1.0 + 0.9 / 2.0), 1e-12);
}

TEST(WelchTest, RectangularSingleSegmentIsExactlyParseval) {
  // One segment, no taper, no detrend: sum_k P_k df is the mean square exactly.
  const std::vector<double> x = WhiteNoise(1000, 2.0, 7);
  WelchOptions options;
  options.resolution_hz = 0.1;
  options.window = Window::kRectangular;
  options.detrend = Detrend::kNone;
  const WelchEstimator welch(100.0, x.size(), options);
  const PsdEstimate estimate = welch.Estimate(x);
  double sum = 0.0;
  for (double p : estimate.psd) sum += p * estimate.plan.resolution_hz;
  double mean_square = 0.0;
  for (double v : x) mean_square += v * v / static_cast<double>(x.size());
  EXPECT_NEAR(sum, mean_square, 1e-12 * mean_square);
}

// Sum of sines plus white noise: peaks, sine power, noise floor and total rms.
TEST(WelchTest, SumOfSinesPlusWhiteNoise) {
  const double fs = 200.0;
  const size_t n = 40000;  // 200 s: 79 Hann segments at 0.2 Hz, 50 % overlap
  struct Sine {
    double frequency_hz, amplitude, phase;
  };
  // 1.0 Hz on a bin, 3.3 Hz half-way between bins (worst scalloping), 12.34 Hz anywhere.
  const std::vector<Sine> sines = {{1.0, 0.03, 0.3}, {3.3, 0.01, 1.1}, {12.34, 0.004, 2.0}};
  const double sigma = 0.005;
  std::vector<double> x = WhiteNoise(n, sigma, 42);
  for (size_t t = 0; t < n; ++t) {
    for (const Sine& s : sines) {
      x[t] += s.amplitude *
              std::sin(2.0 * kPi * s.frequency_hz * static_cast<double>(t) / fs + s.phase);
    }
  }
  const WelchEstimator welch(fs, n, WelchOptions{});
  const PsdEstimate estimate = welch.Estimate(x);
  const double df = estimate.plan.resolution_hz;
  const double floor_true = 2.0 * sigma * sigma / fs;

  // Noise floor: mean over 20-90 Hz, far from every sine. Each bin has nu = 150, and
  // ~350 bins of which adjacent Hann bins are correlated (0.44): the mean's relative
  // sd is about sqrt(2 / 150 / 175) = 0.9 %, the realized noise variance differs
  // from sigma^2 by sqrt(2 / 40000) = 0.7 %; 4 % is over 3 sd of both together.
  double floor_sum = 0.0;
  int floor_bins = 0;
  for (size_t k = 0; k < estimate.psd.size(); ++k) {
    if (estimate.frequency_hz[k] >= 20.0 && estimate.frequency_hz[k] <= 90.0) {
      floor_sum += estimate.psd[k];
      ++floor_bins;
    }
  }
  const double floor = floor_sum / floor_bins;
  EXPECT_NEAR(floor / floor_true, 1.0, 0.04);
  std::printf("[ measured ] noise floor / 2 sigma^2 / fs = %.4f\n", floor / floor_true);

  for (const Sine& s : sines) {
    // Peak: the largest bin within +-1 Hz is the bin nearest the sine; half a bin
    // (0.1 Hz) is the grid's quantization, inclusive for the half-way sine.
    const size_t centre = static_cast<size_t>(std::lround(s.frequency_hz / df));
    size_t peak = centre - 5;
    for (size_t k = centre - 5; k <= centre + 5; ++k) {
      if (estimate.psd[k] > estimate.psd[peak]) peak = k;
    }
    EXPECT_LE(std::abs(estimate.frequency_hz[peak] - s.frequency_hz), 0.5 * df + 1e-9)
        << s.frequency_hz;
    // Clear of the floor: the smallest sine's peak bin is A^2/2 / (1.5 df) = 107 x the
    // floor on a bin centre, 77 x at worst scalloping (-1.4 dB); 30 x leaves margin.
    EXPECT_GT(estimate.psd[peak], 30.0 * floor) << s.frequency_hz;
    // Power: the bins within +-4 of the peak hold the Hann main lobe (+-2 bins) and
    // all but ~0.05 % of the sidelobes; minus the noise floor over those bins, it is
    // A^2 / 2 within 2 % (the noise inside the bins scatters by ~1 % of the
    // smallest sine's power).
    double power = 0.0;
    for (size_t k = peak - 4; k <= peak + 4; ++k) power += (estimate.psd[k] - floor) * df;
    EXPECT_NEAR(power / (0.5 * s.amplitude * s.amplitude), 1.0, 0.02) << s.frequency_hz;
    std::printf("[ measured ] sine %.2f Hz: peak at %.2f Hz, power / (A^2/2) = %.4f\n",
                s.frequency_hz, estimate.frequency_hz[peak],
                power / (0.5 * s.amplitude * s.amplitude));
  }

  // Total rms (Parseval): the PSD's rms equals the detrended time-domain rms, and the
  // expected sqrt(sum A^2/2 + sigma^2), within 1 %: the Hann weighting of each
  // segment and the realized noise make the mean squares differ by well under 1 %.
  const RmsSummary summary = SummarizeRms(estimate);
  double expected_ms = sigma * sigma;
  for (const Sine& s : sines) expected_ms += 0.5 * s.amplitude * s.amplitude;
  EXPECT_NEAR(summary.rms / TimeDomainRms(x), 1.0, 0.01);
  std::printf("[ measured ] rms: PSD / time domain = %.4f, PSD / expected = %.4f\n",
              summary.rms / TimeDomainRms(x), summary.rms / std::sqrt(expected_ms));
  EXPECT_NEAR(summary.rms / std::sqrt(expected_ms), 1.0, 0.01);

  // 1/3 octaves: the bands add up to the total over their span. At 1 Hz a band is
  // only 0.23 Hz wide, narrower than the Hann main lobe (+-0.4 Hz at 0.2 Hz
  // resolution), so the sine's power spreads over the 0.8, 1 and 1.25 Hz bands:
  // those three together hold A^2 / 2 within 3 % (the leakage beyond them is < 0.1 %).
  ASSERT_FALSE(summary.third_octave.empty());
  double band_ms = 0.0;
  double around_1hz_ms = 0.0;
  for (const ride::BandRms& band : summary.third_octave) {
    band_ms += band.rms * band.rms;
    if (band.center_hz > 0.7 && band.center_hz < 1.3) around_1hz_ms += band.rms * band.rms;
  }
  EXPECT_NEAR(around_1hz_ms / (0.5 * 0.03 * 0.03), 1.0, 0.03);
  const double span_ms =
      std::pow(ride::Rms(estimate.ToSpectrum(), summary.third_octave.front().lower_hz,
                         summary.third_octave.back().upper_hz),
               2.0);
  EXPECT_NEAR(band_ms, span_ms, 1e-9 * span_ms);
  EXPECT_LE(summary.third_octave.back().upper_hz, 100.0);  // none above Nyquist
}

TEST(WelchTest, DetrendRemovesMeanAndRamp) {
  const double fs = 100.0;
  const size_t n = 4000;
  std::vector<double> x = WhiteNoise(n, 1.0, 3);
  std::vector<double> ramp = x;
  for (size_t t = 0; t < n; ++t) ramp[t] += 50.0 + 0.5 * static_cast<double>(t) / fs;
  WelchOptions options;
  options.resolution_hz = 1.0;
  options.detrend = Detrend::kLinear;
  const WelchEstimator welch(fs, n, options);
  const PsdEstimate clean = welch.Estimate(x);
  const PsdEstimate trended = welch.Estimate(ramp);
  // Linear detrending removes an offset plus a ramp exactly (the fit is linear in x).
  for (size_t k = 0; k < clean.psd.size(); ++k) {
    EXPECT_NEAR(trended.psd[k], clean.psd[k], 1e-9 * (1.0 + clean.psd[k]));
  }
  // Without detrending the ramp leaks into the low bins.
  options.detrend = Detrend::kNone;
  const PsdEstimate raw = WelchEstimator(fs, n, options).Estimate(ramp);
  EXPECT_GT(raw.psd[1], 10.0 * clean.psd[1]);
}

TEST(WelchTest, ChiSquareFactorsMatchTables) {
  // chi-square quantiles, 40 dof: 0.975 -> 59.342, 0.025 -> 24.433 (Abramowitz & Stegun
  // Table 26.8).
  const auto [lower, upper] = ChiSquareIntervalFactors(40.0, 0.95);
  EXPECT_NEAR(lower, 40.0 / 59.3417, 1e-4);
  EXPECT_NEAR(upper, 40.0 / 24.4330, 1e-4);
  const std::vector<double> psd = {1.0, 2.0};
  const std::vector<double> nu = {40.0};
  const ConfidenceBand band = ChiSquareBand(psd, nu, 0.95);
  EXPECT_NEAR(band.lower[1], 2.0 * lower, 1e-12);
  EXPECT_NEAR(band.upper[1], 2.0 * upper, 1e-12);
}

struct Coverage {
  double inside = 0.0, below = 0.0, above = 0.0, variance_edof = 0.0;
};

// Seeded Monte Carlo: how often does the true PSD of an AR(1) process lie inside the
// chi-square band of a Welch estimate, over `trials` records and every interior bin.
Coverage MonteCarloCoverage(const WelchOptions& options, double phi, int trials,
                            std::uint64_t seed = 2024) {
  const double fs = 100.0;
  const WelchPlan plan = PlanWelch(fs, 1 << 20, options);
  const size_t n = static_cast<size_t>((39 - 1) * plan.step + plan.segment_length);
  const WelchEstimator welch(fs, n, options);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Coverage coverage;
  double count = 0.0;
  double sum_ratio = 0.0;
  double sum_ratio2 = 0.0;
  std::vector<double> x(n);
  for (int trial = 0; trial < trials; ++trial) {
    double state = normal(rng) / std::sqrt(1.0 - phi * phi);  // stationary start
    for (size_t t = 0; t < n; ++t) {
      state = phi * state + normal(rng);
      x[t] = state;
    }
    const PsdEstimate estimate = welch.Estimate(x);
    const ConfidenceBand band = ChiSquareBand(estimate, 0.95);
    for (size_t k = static_cast<size_t>(estimate.first_reliable_bin); k + 1 < estimate.psd.size();
         ++k) {
      const double w = 2.0 * kPi * estimate.frequency_hz[k] / fs;
      // AR(1) one-sided PSD: 2 / fs / |1 - phi e^{-iw}|^2 (unit innovations).
      const double truth = 2.0 / fs / (1.0 - 2.0 * phi * std::cos(w) + phi * phi);
      if (truth < band.lower[k]) {
        coverage.below += 1.0;
      } else if (truth > band.upper[k]) {
        coverage.above += 1.0;
      } else {
        coverage.inside += 1.0;
      }
      const double ratio = estimate.psd[k] / truth;
      sum_ratio += ratio;
      sum_ratio2 += ratio * ratio;
      count += 1.0;
    }
  }
  coverage.inside /= count;
  coverage.below /= count;
  coverage.above /= count;
  const double mean = sum_ratio / count;
  // var(S_hat / S) = 2 / nu for a scaled chi-square.
  coverage.variance_edof = 2.0 * mean * mean / (sum_ratio2 / count - mean * mean);
  return coverage;
}

// Bins from first_reliable_bin (2: Hann with mean removal biases bin 1, see welch.h;
// the DetrendBiasesTheFirstBinOnly test) to N/2 - 1.
// Tolerances: 400 records x 30 interior bins = 12000 bin-trials; adjacent Hann bins
// are correlated, so count ~6000 independent: the binomial sd of a 95 % coverage is
// then 0.28 % (of a 2.5 % tail 0.2 %). +-1.2 % on the coverage and +-0.9 % on each
// tail is about 4 sd; the EDOF from the scatter (var = 2 S^2 / nu) has a relative sd
// of about sqrt(2 / 6000) x (1 + kurtosis term) ~ 3 %, so +-10 % is a loose check of
// the formula, not of luck. (The chi-square law is exact for independent segments,
// the Satterthwaite approximation of Welch 1967 for overlapped ones.)
TEST(WelchTest, ConfidenceBandCoverageIndependentSegments) {
  WelchOptions options;
  options.resolution_hz = 100.0 / 64.0;
  options.overlap = 0.0;
  const Coverage c = MonteCarloCoverage(options, 0.5, 400);
  std::printf("[ measured ] independent: inside %.4f below %.4f above %.4f edof %.2f (78)\n",
              c.inside, c.below, c.above, c.variance_edof);
  EXPECT_NEAR(c.inside, 0.95, 0.012);
  EXPECT_NEAR(c.below, 0.025, 0.009);
  EXPECT_NEAR(c.above, 0.025, 0.009);
  EXPECT_NEAR(c.variance_edof / 78.0, 1.0, 0.10);
}

TEST(WelchTest, ConfidenceBandCoverageOverlappedHann) {
  WelchOptions options;
  options.resolution_hz = 100.0 / 64.0;  // N = 64, 50 % overlap, 39 segments
  const Coverage c = MonteCarloCoverage(options, 0.5, 400);
  const double nu = 36.0 * 39 * 39 / (19.0 * 39 - 1.0);
  std::printf("[ measured ] Hann 50%%: inside %.4f below %.4f above %.4f edof %.2f (%.2f)\n",
              c.inside, c.below, c.above, c.variance_edof, nu);
  EXPECT_NEAR(c.inside, 0.95, 0.012);
  EXPECT_NEAR(c.below, 0.025, 0.009);
  EXPECT_NEAR(c.above, 0.025, 0.009);
  EXPECT_NEAR(c.variance_edof / nu, 1.0, 0.10);
}

// The reason for first_reliable_bin: with Hann and mean removal bin 1 reads low
// (~0.82 of the truth for this AR(1) process), bin 2 and up are unbiased (1 %).
TEST(WelchTest, DetrendBiasesTheFirstBinOnly) {
  WelchOptions options;
  options.resolution_hz = 100.0 / 64.0;
  options.overlap = 0.0;
  const size_t n = 39 * 64;
  const WelchEstimator welch(100.0, n, options);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> mean(4, 0.0);
  const int trials = 300;
  std::vector<double> x(n);
  for (int trial = 0; trial < trials; ++trial) {
    double state = normal(rng) / std::sqrt(0.75);
    for (double& v : x) v = state = 0.5 * state + normal(rng);
    const PsdEstimate estimate = welch.Estimate(x);
    EXPECT_EQ(estimate.first_reliable_bin, 2);
    for (size_t k = 1; k < 4; ++k) {
      const double w = 2.0 * kPi * estimate.frequency_hz[k] / 100.0;
      mean[k] += estimate.psd[k] / (2.0 / 100.0 / (1.25 - std::cos(w))) / trials;
    }
  }
  // sd of each mean: sqrt(2 / 78 / 300) = 0.9 %.
  EXPECT_LT(mean[1], 0.9);
  EXPECT_NEAR(mean[2], 1.0, 0.04);
  EXPECT_NEAR(mean[3], 1.0, 0.04);
}

TEST(WelchTest, WholeTimeHistoryAndConcurrentEstimates) {
  std::string text = "time_s,front_accel_g,string_pot_in\n";
  const std::vector<double> a = WhiteNoise(2000, 0.01, 1);
  const std::vector<double> b = WhiteNoise(2000, 0.1, 2);
  for (size_t t = 0; t < a.size(); ++t) {
    char line[128];
    std::snprintf(line, sizeof(line), "%.3f,%.10g,%.10g\n", static_cast<double>(t) / 100.0, a[t],
                  b[t]);
    text += line;
  }
  const TimeHistory history = ParseTimeHistoryCsv(text, "mem.csv");
  WelchOptions options;
  options.resolution_hz = 1.0;
  const std::vector<PsdEstimate> psds = WelchPsd(history, options);
  ASSERT_EQ(psds.size(), 2u);
  EXPECT_EQ(psds[0].name, "front_accel_g");
  EXPECT_EQ(psds[1].unit, "in");
  EXPECT_NEAR(SummarizeRms(psds[1]).rms / 0.1, 1.0, 0.05);  // 2000 samples: sd ~1.6 %
  // One estimator used from several threads gives the same result as serially.
  const WelchEstimator welch(history.sample_rate_hz, history.size(), options);
  const std::vector<double> reference = welch.Estimate(b).psd;
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] {
      for (int r = 0; r < 20; ++r) {
        if (welch.Estimate(b).psd != reference) ++mismatches[static_cast<size_t>(i)];
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
  // A too-short history names its file.
  options.resolution_hz = 0.01;
  EXPECT_THROW(WelchPsd(history, options), UserError);
}

}  // namespace
}  // namespace railopt::signal
