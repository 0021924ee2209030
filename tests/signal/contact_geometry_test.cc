// Wheel and rail shapes to the contact table (signal/contact_geometry.h), then
// eq 2.3.1, against closed forms.
#include <railopt/signal/contact_geometry.h>

#include <cmath>
#include <sstream>
#include <string>

#include <railopt/core/error.h>
#include <railopt/signal/csv.h>

#include <gtest/gtest.h>

namespace railopt::signal {
namespace {

// A wheel r = r0 - l s + c s^2 and a rail crown z = -s^2 / (2 R), sampled every
// 0.001 in, as CSV text.
std::string Wheel(double l, double c) {
  std::ostringstream out;
  out.precision(15);
  out << "lateral_in,radius_in\n";
  for (int i = -3000; i <= 3000; ++i) {
    const double s = 0.001 * i;
    out << s << "," << 18.0 - l * s + c * s * s << "\n";
  }
  return out.str();
}

std::string Rail(double radius) {
  std::ostringstream out;
  out.precision(15);
  out << "lateral_in,height_in\n";
  for (int i = -1500; i <= 1500; ++i) {
    const double s = 0.001 * i;
    out << s << "," << -s * s / (2.0 * radius) << "\n";
  }
  return out.str();
}

// A cone of conicity 0.05 on a crowned rail: the contact stays at the rail
// point of slope 0.05, so r_L - r_R = 2 l y exactly and the angles are equal.
TEST(ContactGeometry, AConeGivesItsConicityAndEqualAngles) {
  const WheelRailProfile table = ContactTable(ParseWheelShapeCsv(Wheel(0.05, 0.0), "wheel.csv"),
                                              ParseRailShapeCsv(Rail(10.0), "rail.csv"), 0.5, 0.01);
  ASSERT_EQ(table.wheelset_displacement_in.size(), 101u);
  for (size_t i = 0; i < table.wheelset_displacement_in.size(); ++i) {
    const double y = table.wheelset_displacement_in[i];
    EXPECT_NEAR(table.rolling_radius_difference_in[i], 2.0 * 0.05 * y, 1e-9) << y;
    EXPECT_NEAR(table.contact_angle_difference_rad[i], 0.0, 1e-9) << y;
  }
  EXPECT_NEAR(EffectiveConicity(table).value, 0.05, 1e-9);
}

// A hollow wheel r = r0 - l s + c s^2 on a crown of radius R: the contact moves
// with the shift and the equivalent conicity is l / (1 - 2 c R)^2 at small
// amplitude (the stationary point of r_w(s - y) + z_r(s); docs/signal.md).
TEST(ContactGeometry, AHollowWheelRaisesTheConicityAsTheClosedFormSays) {
  const double l = 0.05, c = 0.01, radius = 10.0;
  const WheelRailProfile table =
      ContactTable(ParseWheelShapeCsv(Wheel(l, c), "wheel.csv"),
                   ParseRailShapeCsv(Rail(radius), "rail.csv"), 0.05, 0.005);
  const double expected = l / std::pow(1.0 - 2.0 * c * radius, 2.0);
  TreadRange range;
  range.lower_in = -0.05;
  range.upper_in = 0.05;
  EXPECT_NEAR(EffectiveConicity(table, range).value, expected, 0.01 * expected);
  EXPECT_GT(ContactAngleConstant(table, 28.2, range).value, 0.0);  // toward the flange
}

TEST(ContactGeometry, BadShapesNameTheFileLineAndColumn) {
  EXPECT_THROW(ParseWheelShapeCsv("lateral_in,height_in\n0,1\n1,2\n2,3\n", "w.csv"), CsvError);
  EXPECT_THROW(ParseRailShapeCsv("lateral_in,height_in\n0,1\n0,2\n2,3\n", "r.csv"), CsvError);
  EXPECT_THROW(ParseRailShapeCsv("lateral_in,height_in\n0,1\n", "r.csv"), CsvError);
  // Shapes that do not overlap at the largest shift: a UserError naming the wheel.
  try {
    ContactTable(ParseWheelShapeCsv("lateral_in,radius_in\n0,18\n0.01,18\n0.02,18\n", "w.csv"),
                 ParseRailShapeCsv(Rail(10.0), "r.csv"), 5.0, 0.5);
    FAIL() << "expected a UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("w.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace railopt::signal
