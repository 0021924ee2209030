#include <railopt/signal/weighting_filter.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/core/units.h>
#include <railopt/signal/welch.h>

namespace railopt::signal {
namespace {

using units::kPi;

// The phasor a + i b of the tone at f_hz in y[first..], y ~ a sin(wt) + b cos(wt)
// = Im((a + i b) e^{iwt}), by least squares (exact for a pure tone whatever the
// number of cycles): its modulus is the amplitude, its argument the phase.
std::complex<double> Phasor(const std::vector<double>& y, size_t first, double f_hz, double fs) {
  double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
  for (size_t i = first; i < y.size(); ++i) {
    const double w = 2 * kPi * f_hz * static_cast<double>(i) / fs;
    const double s = std::sin(w), c = std::cos(w);
    ss += s * s, cc += c * c, sc += s * c, ys += y[i] * s, yc += y[i] * c;
  }
  const double det = ss * cc - sc * sc;
  const double a = (ys * cc - yc * sc) / det;  // y = a sin + b cos
  const double b = (yc * ss - ys * sc) / det;
  return {a, b};
}

// ISO 8041-1:2017 Table B.3 (Wd), 4 significant figures, at the exact centres
// 10^(n/10) Hz (the same transcription as tests/ride/iso2631_test.cc).
struct WdFactor {
  int n;
  double wd;
};
const std::vector<WdFactor> kTableB3 = {
    {-10, 0.06242}, {-6, 0.3682},  {-3, 0.854},   {0, 1.011},   {2, 0.9707},
    {3, 0.8913},    {5, 0.6398},   {7, 0.4081},   {10, 0.2017}, {12, 0.1266},
    {14, 0.07958},  {16, 0.04965}, {18, 0.02946}, {19, 0.0213},
};

TEST(WeightedRecordTest, ToneGainsMatchIso8041TableB3At200Hz) {
  // 200 Hz, the ride-test rate: 0.1 to 80 Hz. A 100 s tone, measured after 40 s
  // (the high pass has settled); the gain must match the table to its four figures.
  constexpr double fs = 200.0;
  for (const WdFactor& r : kTableB3) {
    const double f = std::pow(10.0, r.n / 10.0);
    std::vector<double> x(20000);
    for (size_t i = 0; i < x.size(); ++i)
      x[i] = std::sin(2 * kPi * f * static_cast<double>(i) / fs);
    const std::vector<double> y = WeightedRecord(x, fs, ride::Weighting::kWd);
    const double gain = std::abs(Phasor(y, 8000, f, fs));
    EXPECT_NEAR(gain, r.wd, 6e-4 * r.wd) << f << " Hz";
  }
}

TEST(WeightedRecordTest, KeepsTheAnalogueFiltersCausalPhase) {
  // Output phase of a tone against the input: arg H(j 2 pi f) of ISO 2631-1
  // Annex A (a zero-phase filter would give 0).
  constexpr double fs = 200.0;
  for (double f : {0.5, 2.0, 8.0}) {
    std::vector<double> x(12000);
    for (size_t i = 0; i < x.size(); ++i)
      x[i] = std::sin(2 * kPi * f * static_cast<double>(i) / fs);
    const std::complex<double> out =
        Phasor(WeightedRecord(x, fs, ride::Weighting::kWd), 6000, f, fs);
    const std::complex<double> in = Phasor(x, 6000, f, fs);
    const double measured = std::arg(out / in);
    const double expected = std::arg(ride::WeightingResponse(ride::Weighting::kWd, f));
    EXPECT_NEAR(std::remainder(measured - expected, 2 * kPi), 0.0, 1e-3) << f << " Hz";
    EXPECT_GT(std::abs(expected), 0.05) << f << " Hz";  // the check is not trivially 0
  }
}

TEST(WeightedRecordTest, RmsOfNoiseAgreesWithTheWeightedPsd) {
  // Five minutes of white noise at 200 Hz: the time-domain weighted rms and the
  // frequency-domain one (ride::WeightedRms of the Welch PSD) estimate the same
  // quantity; they differ by the estimates' scatter, well under 2 %.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(60000);
  for (double& v : x) v = normal(rng) + 3.0;  // an offset: the filter blocks dc
  const std::vector<double> y = WeightedRecord(x, 200.0, ride::Weighting::kWd);
  double sum = 0;
  for (double v : y) sum += v * v;
  const double time_rms = std::sqrt(sum / static_cast<double>(y.size()));
  const PsdEstimate psd = WelchEstimator(200.0, x.size(), WelchOptions{}, "noise").Estimate(x);
  const double psd_rms = ride::WeightedRms(psd.ToSpectrum(), ride::Weighting::kWd);
  EXPECT_NEAR(time_rms / psd_rms, 1.0, 0.02);
  EXPECT_GT(time_rms, 0.1);
}

TEST(WeightedRecordTest, EmptyRecordGivesEmptyResult) {
  EXPECT_TRUE(WeightedRecord({}, 200.0, ride::Weighting::kWd).empty());
}

}  // namespace
}  // namespace railopt::signal
