#include <railopt/ride/sperling.h>

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace railopt::ride {
namespace {

constexpr double kCmPerIn = 2.54;

// Sperling's classic sinusoid formula (Sperling 1941, as in Garg & Dukkipati
// 1984): W_z = 0.896 (a^3 F(f) / f)^(1/10), a the peak acceleration in
// cm/s^2, F(f) the piecewise frequency correction of each direction.
double ClassicWz(double a_cm_s2, double f, SperlingDirection d) {
  double correction;
  if (d == SperlingDirection::kVertical) {
    correction = f < 5.9 ? 0.325 * f * f : (f < 20.0 ? 400.0 / (f * f) : 1.0);
  } else {
    correction = f < 5.4 ? 0.8 * f * f : (f < 26.0 ? 650.0 / (f * f) : 1.0);
  }
  return 0.896 * std::pow(a_cm_s2 * a_cm_s2 * a_cm_s2 * correction / f, 0.1);
}

// The B(f) weighting written out independently of the library.
double BVertical(double f) {
  const double num = 1.911 * f * f + std::pow(0.25 * f * f, 2);
  const double den = std::pow(1.0 - 0.277 * f * f, 2) + std::pow(1.563 * f - 0.0368 * f * f * f, 2);
  return 0.588 * std::sqrt(num / den);
}

// A sinusoid of peak amplitude a_in_s2 (in/s^2) at f0 as a spectrum: a
// triangle 0.1 % wide with area (mean square) a^2 / 2.
Spectrum Sine(double a_in_s2, double f0) {
  const double half_width = 5e-4 * f0;
  const double peak = a_in_s2 * a_in_s2 / 2.0 / half_width;
  return Spectrum{{f0 - half_width, f0, f0 + half_width}, {0.0, peak, 0.0}};
}

TEST(SperlingTest, WeightingIsTheSperlingBetzholdCurve) {
  for (double f : {0.5, 1.0, 2.0, 5.0, 10.0, 30.0}) {
    EXPECT_NEAR(SperlingWeighting(SperlingDirection::kVertical, f), BVertical(f), 1e-15);
    EXPECT_NEAR(SperlingWeighting(SperlingDirection::kLateral, f), 1.25 * BVertical(f), 1e-15);
  }
  EXPECT_EQ(SperlingWeighting(SperlingDirection::kVertical, 0.0), 0.0);
}

TEST(SperlingTest, SpectrumOfASineGivesTheSineFormula) {
  // W_z of the spectral form for one sinusoid is (a B(f0))^0.3 exactly; the
  // 0.1 %-wide triangle changes B by < 1e-3 across it, W_z by < 1e-4.
  for (auto d : {SperlingDirection::kLateral, SperlingDirection::kVertical}) {
    for (double f0 : {0.8, 1.0, 2.5, 6.3, 12.5, 25.0}) {
      const double a_in = 10.0;  // in/s^2 peak, 25.4 cm/s^2
      const double b = (d == SperlingDirection::kLateral ? 1.25 : 1.0) * BVertical(f0);
      const double expected = std::pow(a_in * kCmPerIn * b, 0.3);
      EXPECT_NEAR(SperlingWz(Sine(a_in, f0), d), expected, 1e-4 * expected) << f0;
      EXPECT_NEAR(SperlingWzSine(a_in * kCmPerIn, f0, d), expected, 1e-12 * expected);
    }
  }
}

TEST(SperlingTest, AgreesWithTheClassicPiecewiseFormula) {
  // The smooth B(f) is Sperling and Betzhold's fit to the piecewise F(f)/f; the
  // two published definitions differ by up to 3.2 % in W_z between 0.8 and
  // 12.5 Hz (vertical 2.7 %, lateral 3.2 %, largest at 0.8 Hz and above 10 Hz)
  // and up to 5.7 % over 0.5-20 Hz. This is a difference of definitions, so the
  // tolerance is that envelope, not a numerical error.
  for (auto d : {SperlingDirection::kLateral, SperlingDirection::kVertical}) {
    for (int n = -1; n <= 11; ++n) {  // 0.79 ... 12.6 Hz
      const double f0 = std::pow(10.0, n / 10.0);
      const double a_in = 4.0;
      const double classic = ClassicWz(a_in * kCmPerIn, f0, d);
      EXPECT_NEAR(SperlingWz(Sine(a_in, f0), d), classic, 3.3e-2 * classic) << f0;
    }
    // 0.55 rather than 0.5 Hz: a sine on the 0.5 Hz edge would be half clipped.
    for (double f0 : {0.55, 0.63, 16.0, 20.0}) {
      const double classic = ClassicWz(4.0 * kCmPerIn, f0, d);
      EXPECT_NEAR(SperlingWz(Sine(4.0, f0), d), classic, 5.8e-2 * classic) << f0;
    }
  }
}

TEST(SperlingTest, ScalesWithThePointThreePowerAndIgnoresOutOfRangeContent) {
  const Spectrum s = Sine(3.0, 1.2);
  Spectrum s4 = s;
  for (double& v : s4.psd) v *= 16.0;  // amplitude x 4
  EXPECT_NEAR(SperlingWz(s4, SperlingDirection::kLateral),
              std::pow(4.0, 0.3) * SperlingWz(s, SperlingDirection::kLateral), 1e-12);
  // Content below 0.5 Hz or above 30 Hz is outside Sperling's range.
  EXPECT_EQ(SperlingWz(Sine(100.0, 0.3), SperlingDirection::kLateral), 0.0);
  EXPECT_EQ(SperlingWz(Sine(100.0, 40.0), SperlingDirection::kVertical), 0.0);
}

TEST(SperlingTest, BroadbandResultDoesNotDependOnTheGrid) {
  // The spectral form integrates, so refining the grid converges (here a
  // smooth resonance; 400 vs 8000 log-spaced points agree to 1e-4).
  auto make = [](int n) {
    Spectrum s;
    for (int i = 0; i < n; ++i) {
      const double f = 0.1 * std::pow(500.0, static_cast<double>(i) / (n - 1));
      s.frequency_hz.push_back(f);
      const double r = f / 1.1;
      s.psd.push_back(25.0 / (std::pow(1.0 - r * r, 2) + std::pow(0.3 * r, 2)));
    }
    return s;
  };
  const double coarse = SperlingWz(make(400), SperlingDirection::kLateral);
  const double fine = SperlingWz(make(8000), SperlingDirection::kLateral);
  EXPECT_NEAR(coarse, fine, 1e-4 * fine);
  EXPECT_GT(fine, 1.0);
}

}  // namespace
}  // namespace railopt::ride
