#include <railopt/ride/en12299.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/core/units.h>
#include <railopt/ride/iso2631.h>

namespace railopt::ride {
namespace {

using units::kInchesPerMeter;

TEST(ChiSquareTest, QuantilesMatchTheTables) {
  // Standard chi-square table values (Abramowitz & Stegun Table 26.8), printed
  // to 3-4 decimals: tolerance half a unit of the last printed digit.
  EXPECT_NEAR(ChiSquareQuantile(1.0, 0.95), 3.8415, 5e-5);
  EXPECT_NEAR(ChiSquareQuantile(2.0, 0.95), 5.9915, 5e-5);
  EXPECT_NEAR(ChiSquareQuantile(5.0, 0.95), 11.0705, 5e-5);
  EXPECT_NEAR(ChiSquareQuantile(10.0, 0.95), 18.3070, 5e-5);
  EXPECT_NEAR(ChiSquareQuantile(30.0, 0.95), 43.7730, 5e-5);
  EXPECT_NEAR(ChiSquareQuantile(100.0, 0.95), 124.342, 5e-4);
  EXPECT_NEAR(ChiSquareQuantile(10.0, 0.05), 3.9403, 5e-5);
  // nu = 2: closed form -2 ln(1 - p).
  EXPECT_NEAR(ChiSquareQuantile(2.0, 0.99), -2.0 * std::log(0.01), 1e-10);
  // Very large nu: Cornish-Fisher nu + z sqrt(2 nu) + 2 (z^2 - 1) / 3 + O(nu^-1/2).
  const double nu = 1e6;
  const double z = 1.6448536;
  EXPECT_NEAR(ChiSquareQuantile(nu, 0.95), nu + z * std::sqrt(2.0 * nu) + 2.0 * (z * z - 1.0) / 3.0,
              1e-2);
  // No step where the implementation switches to Wilson-Hilferty (nu = 1e5).
  EXPECT_NEAR(ChiSquareQuantile(1e5 * (1.0 - 1e-12), 0.95),
              ChiSquareQuantile(1e5 * (1.0 + 1e-12), 0.95), 1e-7 * 1e5);
  // Non-integer nu is monotonic in nu.
  EXPECT_LT(ChiSquareQuantile(3.3, 0.95), ChiSquareQuantile(3.4, 0.95));
}

TEST(ChiSquareTest, QuantilesAreExactWhereTheCdfHasAClosedForm) {
  // nu = 2: F(x) = 1 - exp(-x/2); nu = 4: F(x) = 1 - exp(-x/2) (1 + x/2). The
  // root finder stops at 1e-14 relative: tolerance 1e-12 relative (for p near 1
  // the lower cdf itself limits x to eps / density: not tested there).
  for (double p : {1e-6, 0.01, 0.05, 0.5, 0.95, 0.99, 0.999}) {
    const double x2 = ChiSquareQuantile(2.0, p);
    EXPECT_NEAR(x2, -2.0 * std::log1p(-p), 1e-12 * x2) << p;
    const double x4 = ChiSquareQuantile(4.0, p);
    const double f4 = 1.0 - std::exp(-0.5 * x4) * (1.0 + 0.5 * x4);
    EXPECT_NEAR(f4, p, 1e-12 * std::max(p, 1e-3)) << p;
  }
}

// A narrow band of white noise of level s0 ((m/s^2)^2/Hz) on [f0, f0 + b] Hz,
// in internal units ((in/s^2)^2/Hz).
Spectrum Band(double f0, double b, double s0_si) {
  return Spectrum{
      {f0, f0 + b},
      {s0_si * kInchesPerMeter * kInchesPerMeter, s0_si * kInchesPerMeter * kInchesPerMeter}};
}

TEST(En12299Test, BandLimitedWhiteNoiseUsesTwoBTDegreesOfFreedom) {
  // Flat spectrum of width B: B_e = B exactly, nu = 2 B T.
  const Spectrum s{{1.0, 3.0}, {1.0, 1.0}};
  const double nu = 2.0 * 2.0 * 5.0;
  EXPECT_NEAR(PercentileOfWindowRms(s), std::sqrt(2.0 * ChiSquareQuantile(nu, 0.95) / nu), 1e-12);
  En12299Options rms_only;
  rms_only.p95 = P95Estimate::kLongTermRms;
  EXPECT_NEAR(PercentileOfWindowRms(s, rms_only), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(PercentileOfWindowRms(Spectrum{{1.0, 2.0}, {0.0, 0.0}}), 0.0);
}

TEST(En12299Test, NmvFromTheLongTermRmsIsSixTimesTheWeightedRootSumSquare) {
  const Spectrum ax = Band(0.9, 0.2, 0.01);
  const Spectrum ay = Band(1.0, 0.3, 0.02);
  const Spectrum az = Band(6.0, 1.0, 0.05);
  En12299Options o;
  o.p95 = P95Estimate::kLongTermRms;
  auto weighted_si = [](const Spectrum& s, Weighting w) {
    return WeightedRms(s, w) / kInchesPerMeter;
  };
  const double expected = 6.0 * std::sqrt(std::pow(weighted_si(ax, Weighting::kWd), 2) +
                                          std::pow(weighted_si(ay, Weighting::kWd), 2) +
                                          std::pow(weighted_si(az, Weighting::kWb), 2));
  EXPECT_NEAR(En12299Nmv(&ax, &ay, &az, o), expected, 1e-12 * expected);
  // Null directions contribute nothing.
  EXPECT_NEAR(En12299Nmv(nullptr, &ay, nullptr, o), 6.0 * weighted_si(ay, Weighting::kWd), 1e-12);
  EXPECT_EQ(En12299Nmv(nullptr, nullptr, nullptr), 0.0);
}

TEST(En12299Test, NmvIsLinearInAmplitudeAndMonotonic) {
  const Spectrum ay = Band(0.8, 0.6, 0.01);
  Spectrum ay2 = ay;
  for (double& v : ay2.psd) v *= 4.0;  // amplitude x 2
  const double n1 = En12299Nmv(nullptr, &ay, nullptr);
  EXPECT_NEAR(En12299Nmv(nullptr, &ay2, nullptr), 2.0 * n1, 1e-12 * n1);
  // Adding a direction or more energy never lowers N_MV.
  const Spectrum az = Band(5.0, 2.0, 0.01);
  EXPECT_GT(En12299Nmv(nullptr, &ay, &az), n1);
  Spectrum wider = Spectrum{{0.8, 1.4, 2.0}, {ay.psd[0], ay.psd[1], ay.psd[1]}};
  EXPECT_GT(En12299Nmv(nullptr, &wider, nullptr), n1);
  // The scatter of 5 s values makes the chi-square P95 exceed the long-term rms.
  En12299Options o;
  o.p95 = P95Estimate::kLongTermRms;
  EXPECT_GT(n1, En12299Nmv(nullptr, &ay, nullptr, o));
}

// x_k = a1 x_{k-1} + a2 x_{k-2} + e_k: a lightly damped 1 Hz resonance, like the
// carbody lateral mode. Its exact one-sided spectrum on [0, fs/2] is
// G(f) = 2 dt var(e) / |1 - a1 z^-1 - a2 z^-2|^2, z = exp(j 2 pi f dt).
TEST(En12299Test, ChiSquareP95MatchesSimulated5sRmsValues) {
  constexpr double kFs = 40.0;
  constexpr double kDt = 1.0 / kFs;
  const double w0 = 2.0 * std::numbers::pi * 1.0;
  const double zeta = 0.1;
  const double r = std::exp(-zeta * w0 * kDt);
  const double theta = w0 * std::sqrt(1.0 - zeta * zeta) * kDt;
  const double a1 = 2.0 * r * std::cos(theta);
  const double a2 = -r * r;

  Spectrum g;
  for (int i = 0; i <= 20000; ++i) {
    const double f = 0.5 * kFs * i / 20000.0;
    const std::complex<double> zi = std::polar(1.0, -2.0 * std::numbers::pi * f * kDt);
    g.frequency_hz.push_back(f);
    g.psd.push_back(2.0 * kDt / std::norm(1.0 - a1 * zi - a2 * zi * zi));
  }

  std::mt19937_64 rng(20240611);
  std::normal_distribution<double> e(0.0, 1.0);
  constexpr int kSamples = 40 * 5 * 6000;  // 6000 windows of 5 s
  std::vector<double> x(kSamples);
  double x1 = 0.0, x2 = 0.0;
  for (int k = -4000; k < kSamples; ++k) {  // 100 s of warm-up
    const double xk = a1 * x1 + a2 * x2 + e(rng);
    x2 = x1;
    x1 = xk;
    if (k >= 0) x[static_cast<size_t>(k)] = xk;
  }
  const std::vector<double> blocks = WindowRms(x, kFs, 5.0);
  ASSERT_EQ(blocks.size(), 6000u);
  const double simulated = Percentile(blocks, 0.95);
  const double predicted = PercentileOfWindowRms(g);
  const double rms = std::sqrt(MeanSquare(g));
  // Sampling error of a 95th percentile from 6000 values is ~0.6 % (1 sigma);
  // the chi-square (two-moment) approximation of the 5 s mean square adds ~1 %
  // for nu ~ 6. 3 % holds both with margin. The long-term rms misses by > 15 %.
  EXPECT_NEAR(predicted, simulated, 0.03 * simulated);
  EXPECT_GT(simulated / rms, 1.15);
}

TEST(En12299Test, TimeHelpers) {
  const std::vector<double> x = {1, -1, 1, -1, 2, -2, 2, -2, 9};
  const std::vector<double> w = WindowRms(x, 2.0, 2.0);  // 4 samples per block
  ASSERT_EQ(w.size(), 2u);                               // the incomplete last block is dropped
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_DOUBLE_EQ(w[1], 2.0);
  EXPECT_DOUBLE_EQ(Percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(Percentile({1.0, 2.0}, 0.95), 1.95);
  EXPECT_DOUBLE_EQ(Percentile({1.0, 2.0}, 1.0), 2.0);
}

TEST(En12299Test, OptionsValidate) {
  std::string error;
  EXPECT_TRUE(En12299Options{}.IsValid(&error));
  En12299Options o;
  o.window_s = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("window_s"), std::string::npos);
  o = En12299Options{};
  o.percentile = 1.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("percentile"), std::string::npos);
}

}  // namespace
}  // namespace railopt::ride
