#include <railopt/core/units.h>

#include <gtest/gtest.h>

namespace railopt::units {
namespace {

TEST(Units, SlugIsATwelfthOfTheInternalMassUnit) {
  // 1 slug = 1 lbf-s^2/ft = 1/12 lbf-s^2/in (the FORTRAN's MC = 100 for 1200 slug).
  EXPECT_NEAR(ToInternal(1200.0, "slug"), 100.0, 1e-12);
}

TEST(Units, CompoundUnitsConvert) {
  std::string error;
  // Cv = 9000 lb-s/ft = 750 lb-s/in (Table 4.5.3 vs section 3.4c).
  EXPECT_NEAR(*Convert(9000.0, "lb-s/ft", "lb-s/in", &error), 750.0, 1e-9);
  // Ca = 400 lb-s^2/ft = 33.3 lb-s^2/in.
  EXPECT_NEAR(*Convert(400.0, "lb-s^2/ft", "lb-s^2/in", &error), 33.333333333, 1e-6);
  EXPECT_NEAR(*Convert(1.0, "ft^3", "in^3", &error), 1728.0, 1e-9);
  EXPECT_NEAR(*Convert(1.0, "hp", "kW", &error), 0.745699872, 1e-6);
  EXPECT_NEAR(*Convert(100.0, "mph", "ft/s", &error), 146.6666667, 1e-6);
  EXPECT_NEAR(*Convert(1.0, "bar", "psi", &error), 14.503774, 1e-5);
  EXPECT_NEAR(*Convert(1.0, "g", "m/s^2", &error), 9.80665, 1e-9);
  // "/" divides by the whole group that follows: in^2/s^2-degR.
  EXPECT_NEAR(*Convert(2.47e5, "in^2/s^2-degR", "ft^2/s^2/degR", &error), 2.47e5 / 144.0, 1e-6);
}

TEST(Units, WrongDimensionIsAnError) {
  std::string error;
  EXPECT_FALSE(Convert(1.0, "lb", "in", &error).has_value());
  EXPECT_NE(error.find("cannot be converted"), std::string::npos) << error;
}

TEST(Units, UnknownUnitIsAnError) {
  std::string error;
  EXPECT_FALSE(Parse("furlong", &error).has_value());
  EXPECT_NE(error.find("unknown unit 'furlong'"), std::string::npos) << error;
  EXPECT_FALSE(Parse("psig", &error).has_value()) << "gauge pressure is deliberately refused";
}

TEST(Units, ExponentsOutOfRangeAreErrorsNotOverflows) {
  std::string error;
  ASSERT_TRUE(Parse("in^99", &error).has_value()) << error;
  EXPECT_EQ(Parse("in^99", &error)->dimension.length, 99);
  EXPECT_FALSE(Parse("in^100", &error).has_value());
  EXPECT_NE(error.find("exponent out of range"), std::string::npos) << error;
  // Once read with atoi (undefined beyond int) and summed into an int.
  EXPECT_FALSE(Parse("s^20005544646", &error).has_value());
  EXPECT_FALSE(Parse("in^-", &error).has_value());
  EXPECT_NE(error.find("bad exponent"), std::string::npos) << error;
  std::string many = "in^99";
  for (int i = 0; i < 10; ++i) many += "-in^99";
  EXPECT_FALSE(Parse(many, &error).has_value());
  EXPECT_NE(error.find("exponents out of range"), std::string::npos) << error;
}

TEST(Units, DimensionlessForms) {
  std::string error;
  ASSERT_TRUE(Parse("", &error).has_value());
  EXPECT_EQ(Parse("", &error)->factor, 1.0);
  EXPECT_NEAR(*Convert(50.0, "%", "1", &error), 0.5, 1e-15);
}

}  // namespace
}  // namespace railopt::units
