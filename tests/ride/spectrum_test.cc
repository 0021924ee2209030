#include <railopt/ride/spectrum.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace railopt::ride {
namespace {

// n points log-spaced over [f0, f1].
std::vector<double> LogGrid(double f0, double f1, int n) {
  std::vector<double> f(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    f[static_cast<size_t>(i)] = f0 * std::pow(f1 / f0, static_cast<double>(i) / (n - 1));
  }
  return f;
}

Spectrum White(const std::vector<double>& f, double level) {
  return Spectrum{f, std::vector<double>(f.size(), level)};
}

TEST(SpectrumTest, IsValidAcceptsAGoodSpectrumAndNamesTheFirstDefect) {
  std::string error;
  EXPECT_TRUE(IsValid(Spectrum{{0.0, 1.0, 2.0}, {1.0, 0.0, 2.0}}, &error));
  EXPECT_TRUE(IsValid(Spectrum{}, nullptr));

  EXPECT_FALSE(IsValid(Spectrum{{1.0, 2.0}, {1.0}}, &error));
  EXPECT_NE(error.find("2 frequencies but 1 psd"), std::string::npos) << error;
  EXPECT_FALSE(IsValid(Spectrum{{1.0, 1.0}, {1.0, 1.0}}, &error));
  EXPECT_NE(error.find("frequency_hz[1]"), std::string::npos) << error;
  EXPECT_FALSE(IsValid(Spectrum{{2.0, 1.0}, {1.0, 1.0}}, &error));
  EXPECT_FALSE(IsValid(Spectrum{{-1.0, 1.0}, {1.0, 1.0}}, &error));
  EXPECT_NE(error.find("frequency_hz[0]"), std::string::npos) << error;
  EXPECT_FALSE(
      IsValid(Spectrum{{1.0, std::numeric_limits<double>::infinity()}, {1.0, 1.0}}, &error));
  EXPECT_FALSE(IsValid(Spectrum{{1.0, 2.0}, {1.0, -1e-30}}, &error));
  EXPECT_NE(error.find("psd[1]"), std::string::npos) << error;
  EXPECT_FALSE(IsValid(Spectrum{{1.0, 2.0}, {std::nan(""), 1.0}}, &error));
}

TEST(SpectrumTest, RmsOfWhiteSpectrumMatchesClosedForm) {
  // rms of a white spectrum S0 on [fa, fb] is sqrt(S0 (fb - fa)); the trapezoid
  // rule is exact for a constant, so only rounding remains (1e-12 relative).
  const Spectrum s = White(LogGrid(0.01, 100.0, 401), 2.5);
  EXPECT_NEAR(Rms(s), std::sqrt(2.5 * (100.0 - 0.01)), 1e-12 * Rms(s));
  // Band edges inside grid intervals are integrated exactly.
  EXPECT_NEAR(Rms(s, 0.3, 7.77), std::sqrt(2.5 * (7.77 - 0.3)), 1e-12);
  // Clipping to the grid, empty and reversed bands.
  EXPECT_NEAR(Rms(s, 0.0, 1.0), std::sqrt(2.5 * (1.0 - 0.01)), 1e-12);
  EXPECT_EQ(Rms(s, 200.0, 300.0), 0.0);
  EXPECT_EQ(Rms(s, 5.0, 5.0), 0.0);
  EXPECT_EQ(Rms(s, 6.0, 5.0), 0.0);
  EXPECT_EQ(Rms(Spectrum{{1.0}, {4.0}}), 0.0);
  EXPECT_EQ(Rms(Spectrum{}), 0.0);
}

TEST(SpectrumTest, PartialIntervalsAreExactForAPsdLinearInFrequency) {
  // psd = 3 + 2 f is linear, so the piecewise-linear interpolant is exact and
  // so is the integral over any band: 3 (b - a) + (b^2 - a^2). Coarse,
  // non-uniform grid on purpose.
  const std::vector<double> f = {0.0, 0.7, 1.9, 2.0, 5.5, 13.0};
  Spectrum s{f, {}};
  for (double x : f) s.psd.push_back(3.0 + 2.0 * x);
  auto exact = [](double a, double b) { return 3.0 * (b - a) + (b * b - a * a); };
  for (auto [a, b] : std::vector<std::pair<double, double>>{
           {0.0, 13.0}, {0.1, 0.2}, {0.5, 1.95}, {1.95, 1.99}, {2.0, 5.5}, {3.3, 12.1}}) {
    EXPECT_NEAR(MeanSquare(s, a, b), exact(a, b), 1e-12 * exact(0.0, 13.0)) << a << " " << b;
  }
}

TEST(SpectrumTest, TrapezoidConvergesOnANonUniformGridForACurvedSpectrum) {
  // S = 1 / (1 + f^2): integral over [0, F] is atan(F). A 2000-point log grid
  // from 1e-3 Hz (plus f = 0) to 1e3 Hz converges to 1e-5 relative (second order).
  std::vector<double> f = LogGrid(1e-3, 1e3, 2000);
  f.insert(f.begin(), 0.0);
  Spectrum s{f, {}};
  for (double x : f) s.psd.push_back(1.0 / (1.0 + x * x));
  EXPECT_NEAR(MeanSquare(s), std::atan(1e3), 1e-5 * std::atan(1e3));
}

TEST(SpectrumTest, ThirdOctaveBandsAreTheIec61260BandsAndSumToTheTotal) {
  const Spectrum s = [] {
    Spectrum out{LogGrid(0.05, 200.0, 3001), {}};
    for (double x : out.frequency_hz) out.psd.push_back(x / (1.0 + std::pow(x - 1.0, 2)));
    return out;
  }();
  // Nominal limits 0.1 and 80 Hz select bands n = -10 ... 19 (30 bands).
  const std::vector<BandRms> bands = ThirdOctaveRms(s, 0.1, 80.0);
  ASSERT_EQ(bands.size(), 30u);
  EXPECT_DOUBLE_EQ(bands.front().center_hz, 0.1);
  EXPECT_NEAR(bands.back().center_hz, std::pow(10.0, 1.9), 1e-12);
  double sum_ms = 0.0;
  for (size_t i = 0; i < bands.size(); ++i) {
    const BandRms& b = bands[i];
    EXPECT_NEAR(b.upper_hz / b.lower_hz, std::pow(10.0, 0.1), 1e-13);
    EXPECT_NEAR(std::sqrt(b.upper_hz * b.lower_hz), b.center_hz, 1e-12 * b.center_hz);
    if (i > 0) {
      EXPECT_NEAR(b.lower_hz, bands[i - 1].upper_hz, 1e-12 * b.lower_hz);
    }
    EXPECT_NEAR(b.rms, Rms(s, b.lower_hz, b.upper_hz), 1e-15);
    sum_ms += b.rms * b.rms;
  }
  // Contiguous bands: the mean squares add up to the total over their span
  // (rounding only).
  const double total = MeanSquare(s, bands.front().lower_hz, bands.back().upper_hz);
  EXPECT_NEAR(sum_ms, total, 1e-12 * total);
}

TEST(SpectrumTest, ThirdOctaveLimitsAcceptNominalCentres) {
  const Spectrum s = White(LogGrid(0.1, 100.0, 50), 1.0);
  // 0.63 (exact 0.631) and 3.15 (exact 3.162) as limits keep their bands.
  const std::vector<BandRms> bands = ThirdOctaveRms(s, 0.63, 3.15);
  ASSERT_EQ(bands.size(), 8u);  // n = -2 ... 5
  EXPECT_NEAR(bands.front().center_hz, std::pow(10.0, -0.2), 1e-12);
  EXPECT_NEAR(bands.back().center_hz, std::pow(10.0, 0.5), 1e-12);
  // A band outside the grid has rms 0; one straddling its end is clipped.
  const std::vector<BandRms> outside = ThirdOctaveRms(s, 200.0, 250.0);
  ASSERT_EQ(outside.size(), 2u);
  EXPECT_EQ(outside[0].rms, 0.0);
  const std::vector<BandRms> edge = ThirdOctaveRms(s, 100.0, 100.0);
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_NEAR(edge[0].rms, std::sqrt(100.0 - edge[0].lower_hz), 1e-12);
}

TEST(SpectrumTest, NominalCentresAreThePreferredNumbers) {
  const std::vector<std::pair<int, double>> expected = {
      {-10, 0.1}, {-3, 0.5}, {-2, 0.63}, {-1, 0.8},  {0, 1.0},   {1, 1.25},  {2, 1.6},
      {5, 3.15},  {8, 6.3},  {9, 8.0},   {11, 12.5}, {15, 31.5}, {19, 80.0}, {20, 100.0}};
  for (auto [n, nominal] : expected) {
    EXPECT_NEAR(NominalThirdOctaveCenterHz(std::pow(10.0, n / 10.0)), nominal, 1e-12 * nominal)
        << n;
  }
}

TEST(SpectrumTest, NonFinitePsdPropagatesInsteadOfAborting) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(Rms(Spectrum{{1.0, 2.0, 3.0}, {1.0, std::nan(""), 1.0}})));
  EXPECT_TRUE(std::isinf(Rms(Spectrum{{1.0, 2.0, 3.0}, {1.0, inf, 1.0}})));
}

TEST(SpectrumDeathTest, AnInvalidGridIsABug) {
  EXPECT_DEATH(Rms(Spectrum{{2.0, 1.0}, {1.0, 1.0}}), "strictly increasing");
  EXPECT_DEATH(Rms(Spectrum{{1.0, 2.0}, {1.0, -1.0}}), "negative psd");
  EXPECT_DEATH(ThirdOctaveRms(Spectrum{}, 0.0, 1.0), "first_center_hz");
}

}  // namespace
}  // namespace railopt::ride
