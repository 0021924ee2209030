#include <railopt/signal/profile.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace railopt::signal {
namespace {

using testing::ExpectCsvError;

// A synthetic profile like Figure 2.3.1: radii linear in the tread with conicity
// lambda, and a flange-root kink beyond 0.46 in where the slope grows tenfold;
// contact angles linear with Delta_1 / a.
std::string Profile(double lambda, double delta1, double half_gauge_in, double noise_in,
                    bool degrees) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, noise_in);
  std::string text = "# synthetic Amcoach-like profile\n";
  text += degrees ? "wheelset_displacement_in,rolling_radius_left_in,rolling_radius_right_in,"
                    "contact_angle_left_deg,contact_angle_right_deg\n"
                  : "wheelset_displacement_in,rolling_radius_left_in,rolling_radius_right_in,"
                    "contact_angle_left_rad,contact_angle_right_rad\n";
  for (int i = -30; i <= 30; ++i) {
    const double y = 0.02 * i;
    auto kink = [](double u) { return u > 0.46 ? 10.0 * (u - 0.46) : 0.0; };
    const double rl = 18.0 + lambda * y + lambda * kink(y) + normal(rng);
    const double rr = 18.0 - lambda * y + lambda * kink(-y) + normal(rng);
    const double dl = 0.025 + delta1 / half_gauge_in * y;
    const double dr = 0.025 - delta1 / half_gauge_in * y;
    const double scale = degrees ? 180.0 / std::numbers::pi : 1.0;
    char line[200];
    std::snprintf(line, sizeof(line), "%.4f,%.9f,%.9f,%.9f,%.9f\n", y, rl, rr, dl * scale,
                  dr * scale);
    text += line;
  }
  return text;
}

TEST(ProfileTest, ConicityOfAnExactLinearTreadIsItsSlope) {
  const WheelRailProfile profile =
      ParseProfileCsv(Profile(0.025, 0.0, 28.2, 0.0, false), "profile.csv");
  ASSERT_EQ(profile.wheelset_displacement_in.size(), 61u);
  TreadRange range;
  range.lower_in = -0.4;
  range.upper_in = 0.4;
  const LinearizationFit fit = EffectiveConicity(profile, range);
  EXPECT_EQ(fit.points, 41);
  // Printed with 9 decimals: exact to ~1e-9 in over 0.8 in.
  EXPECT_NEAR(fit.value, 0.025, 1e-8);
  EXPECT_NEAR(fit.two_extremes, 0.025, 1e-8);
  EXPECT_NEAR(fit.intercept, 0.0, 1e-8);
  EXPECT_LT(fit.residual_rms, 1e-9);
  // The thesis' warning: past 0.46 in the effective conicity increases drastically.
  // Over +-0.6 in the kink (slope x 11 beyond 0.46 in) adds (exactly, by least
  // squares on this grid) 0.0104 to the fitted conicity.
  range.upper_in = 0.6;
  range.lower_in = -0.6;
  EXPECT_GT(EffectiveConicity(profile, range).value, 0.033);
}

TEST(ProfileTest, NoisyProfileGivesTheSlopeWithinItsStandardError) {
  // 1 mil profilometer noise: the fit recovers 0.025 within 3 standard errors, and
  // the standard error itself is about noise * sqrt(2) / (2 sqrt(Sxx)) = 0.00047
  // (the difference of two noisy radii has variance 2 noise^2); its estimate from 39
  // residual dof scatters by ~11 %, so 30 % is about 3 sd.
  const WheelRailProfile profile =
      ParseProfileCsv(Profile(0.025, 0.0, 28.2, 0.001, false), "profile.csv");
  TreadRange range;
  range.lower_in = -0.4;
  range.upper_in = 0.4;
  const LinearizationFit fit = EffectiveConicity(profile, range);
  EXPECT_NEAR(fit.value, 0.025, 3.0 * fit.std_error);
  const double sxx = 2.0 * 0.0004 * (20.0 * 21.0 * 41.0 / 6.0);
  EXPECT_NEAR(fit.std_error / (0.001 * std::sqrt(2.0) / (2.0 * std::sqrt(sxx))), 1.0, 0.3);
  // Through the origin gives the same slope for a centred profile.
  range.fit_intercept = false;
  EXPECT_NEAR(EffectiveConicity(profile, range).value, fit.value, 2.0 * fit.std_error);
}

TEST(ProfileTest, ContactAngleConstantInRadAndDeg) {
  for (bool degrees : {false, true}) {
    const WheelRailProfile profile =
        ParseProfileCsv(Profile(0.025, 0.12, 28.2, 0.0, degrees), "profile.csv");
    const LinearizationFit fit = ContactAngleConstant(profile, 28.2);
    EXPECT_NEAR(fit.value, 0.12, 1e-6) << degrees;
    EXPECT_NEAR(fit.intercept, 0.0, 1e-8) << degrees;
  }
  // Equal left and right slopes: Delta_1 = 0, as the thesis found (Table 2.4.1).
  const WheelRailProfile flat =
      ParseProfileCsv(Profile(0.025, 0.0, 28.2, 0.0, false), "profile.csv");
  EXPECT_NEAR(ContactAngleConstant(flat, 28.2).value, 0.0, 1e-8);
  EXPECT_THROW(ContactAngleConstant(flat, 0.0), UserError);
}

TEST(ProfileTest, DifferenceColumnsAndOtherUnits) {
  const WheelRailProfile profile = ParseProfileCsv(
      "wheelset_displacement_mm,rolling_radius_difference_mm\n-5,-0.5\n0,0\n5,0.5\n", "diff.csv");
  EXPECT_NEAR(profile.wheelset_displacement_in[0], -5.0 / 25.4, 1e-12);
  EXPECT_TRUE(profile.contact_angle_difference_rad.empty());
  const LinearizationFit fit = EffectiveConicity(profile);
  EXPECT_NEAR(fit.value, 0.05, 1e-12);  // 0.5 mm / (2 x 5 mm)
  EXPECT_THROW(ContactAngleConstant(profile, 28.2), UserError);
}

TEST(ProfileTest, BadProfilesAreNamed) {
  auto parse = [](const std::string& text) {
    return [text] { ParseProfileCsv(text, "profile.csv"); };
  };
  ExpectCsvError(parse("rolling_radius_difference_in,wheelset_displacement_in\n0,0\n1,1\n"),
                 "profile.csv", 1, 1, "first column must be the wheelset displacement");
  ExpectCsvError(parse("wheelset_displacement_in,rolling_radius_left_in\n0,0\n1,1\n"),
                 "profile.csv", 1, 0, "must be given together");
  ExpectCsvError(parse("wheelset_displacement_in,contact_angle_left_rad,contact_angle_right_rad"
                       "\n0,0,0\n1,1,1\n"),
                 "profile.csv", 1, 0, "no rolling radius");
  ExpectCsvError(parse("wheelset_displacement_in,rolling_radius_difference_rad\n0,0\n1,1\n"),
                 "profile.csv", 1, 2, "wrong units: 'rad' is not a length unit");
  ExpectCsvError(parse("wheelset_displacement_in,rolling_radius_difference_in,"
                       "contact_angle_difference_in\n0,0,0\n1,1,1\n"),
                 "profile.csv", 1, 3, "not an angle unit");
  ExpectCsvError(parse("wheelset_displacement_in,wheel_in\n0,0\n1,1\n"), "profile.csv", 1, 2,
                 "unknown profile column");
  ExpectCsvError(parse("wheelset_displacement_in,rolling_radius_difference_in\n0,0\n0,1\n"),
                 "profile.csv", 3, 1, "wheelset displacement not increasing");
  ExpectCsvError(parse("wheelset_displacement_in,rolling_radius_difference_in\n0,0\n"),
                 "profile.csv", 2, 0, "too short");
  ExpectCsvError(parse("wheelset_displacement_in,rolling_radius_difference_in\n0,0\n1,\n"),
                 "profile.csv", 3, 2, "empty cell");
  // Too few points in the tread range.
  const WheelRailProfile sparse = ParseProfileCsv(
      "wheelset_displacement_in,rolling_radius_difference_in\n-1,0\n0,0\n1,0\n", "sparse.csv");
  try {
    EffectiveConicity(sparse);
    ADD_FAILURE() << "no error";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("sparse.csv"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("1 profile point(s) in the tread range"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace railopt::signal
