#include <railopt/signal/synthesis.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/signal/welch.h>

namespace railopt::signal {
namespace {

// A ride-like acceleration PSD: a 1 Hz secondary-suspension peak (broad: damping
// ratio 0.3, so the 0.2 Hz Welch bins resolve it) over a floor, to 50 Hz.
ride::Spectrum RideLikePsd() {
  ride::Spectrum psd;
  for (int i = 0; i <= 1000; ++i) {
    const double f = 0.05 * i;
    const double r = f / 1.0;
    const double h2 = 1.0 / ((1.0 - r * r) * (1.0 - r * r) + (2.0 * 0.3 * r) * (2.0 * 0.3 * r));
    psd.frequency_hz.push_back(f);
    psd.psd.push_back(1e-4 * h2 + 1e-6);
  }
  return psd;
}

TEST(SynthesisTest, InterpolatesLinearlyAndIsZeroOutside) {
  const ride::Spectrum psd{{1.0, 2.0, 4.0}, {1.0, 3.0, 1.0}};
  EXPECT_DOUBLE_EQ(InterpolatePsd(psd, 1.5), 2.0);
  EXPECT_DOUBLE_EQ(InterpolatePsd(psd, 3.0), 2.0);
  EXPECT_DOUBLE_EQ(InterpolatePsd(psd, 4.0), 1.0);
  EXPECT_DOUBLE_EQ(InterpolatePsd(psd, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(InterpolatePsd(psd, 4.5), 0.0);
}

TEST(SynthesisTest, RandomPhasePeriodogramIsTheTargetExactly) {
  // Deterministic amplitudes: the full-length rectangular periodogram returns
  // S(f_k) at every bin (to rounding), which pins the scaling of the synthesis and
  // of the Welch density together.
  const ride::Spectrum psd = RideLikePsd();
  SynthesisOptions options;
  options.sample_rate_hz = 100.0;
  options.samples = 5000;
  options.method = SynthesisMethod::kRandomPhase;
  const std::vector<double> x = SynthesizeFromPsd(psd, options);
  WelchOptions welch;
  welch.resolution_hz = 100.0 / 5000.0;
  welch.window = Window::kRectangular;
  welch.detrend = Detrend::kNone;
  const PsdEstimate estimate = WelchEstimator(100.0, x.size(), welch).Estimate(x);
  for (size_t k = 1; k + 1 < estimate.psd.size(); ++k) {
    const double truth = InterpolatePsd(psd, estimate.frequency_hz[k]);
    ASSERT_NEAR(estimate.psd[k], truth, 1e-9 * truth) << k;
  }
}

TEST(SynthesisTest, SeededAndReproducible) {
  const ride::Spectrum psd = RideLikePsd();
  SynthesisOptions options;
  options.samples = 4096;
  const std::vector<double> a = SynthesizeFromPsd(psd, options);
  EXPECT_EQ(a, SynthesizeFromPsd(psd, options));
  options.seed = 2;
  EXPECT_NE(a, SynthesizeFromPsd(psd, options));
  options.samples = 3;
  EXPECT_THROW(SynthesizeFromPsd(psd, options), UserError);
  options.samples = 4096;
  EXPECT_THROW(SynthesizeFromPsd(ride::Spectrum{{1.0, 0.5}, {1.0, 1.0}}, options), UserError);
}

TEST(SynthesisTest, GaussianRoundTripThroughWelch) {
  // PSD -> 327 s Gaussian time history at 200 Hz -> Welch at 0.2 Hz (Hann, 50 %,
  // 129 segments, nu ~ 245).
  const ride::Spectrum psd = RideLikePsd();
  SynthesisOptions options;
  options.sample_rate_hz = 200.0;
  options.samples = 1 << 16;
  options.seed = 11;
  const std::vector<double> x = SynthesizeFromPsd(psd, options);
  const PsdEstimate estimate = WelchEstimator(200.0, x.size(), WelchOptions{}).Estimate(x);
  const ConfidenceBand band = ChiSquareBand(estimate, 0.95);
  int inside = 0;
  int bins = 0;
  double log_ratio = 0.0;
  for (size_t k = 0; k < estimate.psd.size(); ++k) {
    const double f = estimate.frequency_hz[k];
    if (k < static_cast<size_t>(estimate.first_reliable_bin) || f > 45.0) continue;
    const double truth = InterpolatePsd(psd, f);
    if (truth >= band.lower[k] && truth <= band.upper[k]) ++inside;
    log_ratio += std::log(estimate.psd[k] / truth);
    ++bins;
  }
  // ~225 bins of which adjacent ones are correlated: the coverage's sd is ~2 %;
  // 95 % +- 5 % allows the Hann leakage bias at the 1 Hz peak (a few bins) too.
  EXPECT_NEAR(static_cast<double>(inside) / bins, 0.95, 0.05);
  // Mean log ratio: E[log(chi2_nu / nu)] = -1/nu - ... ~ -0.004; its sd over ~112
  // independent bins is sqrt(2 / 245 / 112) = 0.9 %: +-3 % is > 3 sd.
  EXPECT_NEAR(log_ratio / bins, 0.0, 0.03);
  // rms: the synthesis puts sum_k S(f_k) df into the record exactly (on average);
  // a 327 s record of a 1 Hz-dominated process has ~1 % scatter in mean square.
  // The Welch rms is compared over 0.4-50 Hz: below 2 bins the per-segment mean
  // removal and the Hann window take out the record's content under ~0.2 Hz (which
  // the synthesis does put in, on its 0.003 Hz grid), ~3 % of this mean square.
  EXPECT_NEAR(TimeDomainRms(x) / ride::Rms(psd), 1.0, 0.03);
  RmsOptions rms_band;
  rms_band.lower_hz = 0.4;
  rms_band.upper_hz = 50.0;
  EXPECT_NEAR(SummarizeRms(estimate, rms_band).rms / ride::Rms(psd, 0.4, 50.0), 1.0, 0.03);
}

TEST(SynthesisTest, TransferFunctionShapesTheResponse) {
  // y = H x with |H| = 2 and a 90 degree phase: PSD x 4, same realization shifted.
  const ride::Spectrum psd{{0.0, 50.0}, {1.0, 1.0}};
  SynthesisOptions options;
  options.sample_rate_hz = 100.0;
  options.samples = 4000;
  options.method = SynthesisMethod::kRandomPhase;
  const std::vector<std::complex<double>> y = SynthesisCoefficients(psd, options);
  const std::vector<std::complex<double>> h(y.size(), {0.0, 2.0});
  const std::vector<double> x = CoefficientsToTimeHistory(y, options.samples);
  const std::vector<double> response = CoefficientsToTimeHistory(y, options.samples, h);
  EXPECT_NEAR(TimeDomainRms(response) / TimeDomainRms(x), 2.0, 1e-3);
  double correlation = 0.0;
  for (size_t t = 0; t < x.size(); ++t) correlation += x[t] * response[t];
  // In quadrature: the zero-lag correlation of x and its 90-degree shift is only
  // the Nyquist term's (which stays real).
  EXPECT_LT(std::abs(correlation) /
                (static_cast<double>(x.size()) * 2.0 * std::pow(TimeDomainRms(x), 2.0)),
            0.02);
}

TEST(SynthesisTest, WhiteNoiseHasItsDensity) {
  // 1e-6 unit^2/Hz at 200 Hz: variance 1e-4; its Welch PSD reads 1e-6 on average.
  std::vector<double> x(40000, 0.5);
  AddWhiteNoise(x, 200.0, 1e-6, 3);
  double mean = 0.0, square = 0.0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  for (double v : x) square += (v - mean) * (v - mean) / static_cast<double>(x.size());
  EXPECT_NEAR(mean, 0.5, 1e-3);
  EXPECT_NEAR(square, 1e-4, 3e-6);  // the variance of a 40 000-sample variance: 0.7 %
  const PsdEstimate psd = WelchEstimator(200.0, x.size(), WelchOptions{}, "noise").Estimate(x);
  double level = 0.0;
  for (size_t k = 2; k + 1 < psd.psd.size(); ++k) level += psd.psd[k];
  EXPECT_NEAR(level / static_cast<double>(psd.psd.size() - 3), 1e-6, 2e-8);
}

// The in-place path is the same transform on the same values: bit-identical
// (EXPECT_EQ, no tolerance), for even and odd lengths, a band-limited
// coefficient list (the rest zero) and the full one, whose even-length
// Nyquist term takes the power of a complex coefficient as
// CoefficientsToTimeHistory does.
TEST(SynthesisTest, InPlaceTimeHistoryIsBitIdentical) {
  for (const int n : {4096, 1001}) {
    std::vector<std::complex<double>> y(static_cast<size_t>(n / 2 + 1));
    for (size_t k = 1; k < y.size(); ++k)
      y[k] = {std::sin(0.37 * static_cast<double>(k)), std::cos(1.3 * static_cast<double>(k))};
    FftBuffer<std::complex<double>> workspace(y.size());
    FftBuffer<double> out(static_cast<size_t>(n));
    CoefficientsToTimeHistoryInto(y, &workspace, out.span());
    const std::vector<double> full = CoefficientsToTimeHistory(y, n);
    for (size_t t = 0; t < full.size(); ++t) ASSERT_EQ(out[t], full[t]) << n << " t " << t;
    const size_t band = y.size() / 5;
    std::vector<std::complex<double>> padded(y.begin(), y.begin() + static_cast<long>(band));
    padded.resize(y.size(), 0.0);
    CoefficientsToTimeHistoryInto(std::span(y).first(band), &workspace, out.span());
    const std::vector<double> limited = CoefficientsToTimeHistory(padded, n);
    for (size_t t = 0; t < limited.size(); ++t) ASSERT_EQ(out[t], limited[t]) << n << " t " << t;
  }
}

// A buffer of 2 MB or more (the huge-page path) is zeroed and aligned for the
// transforms as a small one.
TEST(SynthesisTest, FftBuffersAreZeroedAndAligned) {
  for (const size_t size : {size_t{10}, size_t{300000}}) {
    FftBuffer<double> b(size);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b.data()) % 16, 0u);
    for (size_t i = 0; i < size; i += 997) EXPECT_EQ(b[i], 0.0);
    FftBuffer<double> moved = std::move(b);
    EXPECT_EQ(moved.size(), size);
    EXPECT_EQ(b.data(), nullptr);
  }
}

}  // namespace
}  // namespace railopt::signal
