#include <railopt/pneumatic/chamber.h>

#include <cmath>

#include <gtest/gtest.h>

#include <railopt/ode/rk4.h>

namespace railopt::pneumatic {
namespace {

// A sealed chamber compressed at a constant rate: P V^n stays constant (eq 4.4.8
// with W = 0), so isothermal (n = 1) keeps P V and the mass P V/(R T).
double CompressSealed(double n, double* mass_ratio) {
  const double v0 = 150.0, rate = -20.0, p0 = 117.2, head = 2.47e5 * 530.0 / 386.0;
  ode::State<1> p = {p0};
  auto rhs = [&](double t, const ode::State<1>& x, ode::State<1>& d) {
    d[0] = ChamberPressureRate(n, head, x[0], v0 + rate * t, 0.0, rate);
  };
  ode::IntegrateRk4<1>(rhs, p, 0.0, 1e-3, 2000,
                       [](long, double, const ode::State<1>&) { return true; });
  const double v1 = v0 + rate * 2.0;
  *mass_ratio = ChamberMass(p[0], v1, 2.47e5, 530.0) / ChamberMass(p0, v0, 2.47e5, 530.0);
  return p[0] * std::pow(v1, n) / (p0 * std::pow(v0, n));
}

TEST(ChamberTest, IsothermalConservesMassAdiabaticKeepsPVk) {
  double mass_iso, mass_adi;
  EXPECT_NEAR(CompressSealed(1.0, &mass_iso), 1.0, 1e-10);
  EXPECT_NEAR(mass_iso, 1.0, 1e-10);  // closed isothermal chamber: mass conserved
  EXPECT_NEAR(CompressSealed(1.4, &mass_adi), 1.0, 1e-10);
  EXPECT_GT(mass_adi, 1.0);  // P V/(R T_s) is not the mass when T rises
}

TEST(ChamberTest, FlowRaisesPressureInProportionToN) {
  const double head = 339145.0;
  const double iso = ChamberPressureRate(1.0, head, 100.0, 150.0, 0.01, 0.0);
  const double adi = ChamberPressureRate(1.4, head, 100.0, 150.0, 0.01, 0.0);
  EXPECT_NEAR(adi / iso, 1.4, 1e-12);
  EXPECT_NEAR(iso, head * 0.01 / 150.0, 1e-12);
}

TEST(ChamberTest, AirspringAndCylinderGeometry) {
  ActuatorGeometry air;  // Table 4.5.1
  const Actuator a(air);
  const ActuatorState s = a.At(0.5);
  EXPECT_DOUBLE_EQ(s.area_a, 25.7 - 3.9 * 0.5);  // eq 4.5.6, b side opposite sign
  EXPECT_DOUBLE_EQ(s.area_b, 25.7 + 3.9 * 0.5);
  EXPECT_DOUBLE_EQ(s.volume_a, 150.0 + 27.3 * 0.5);  // eq 4.5.7
  EXPECT_DOUBLE_EQ(s.volume_b, 150.0 - 27.3 * 0.5);
  EXPECT_DOUBLE_EQ(Actuator::Force(s, 120.0, 110.0), 120.0 * s.area_a - 110.0 * s.area_b);

  ActuatorGeometry cyl;
  cyl.kind = ActuatorKind::kCylinder;
  cyl.dead_volume = 2.5;
  const Actuator c(cyl);
  const ActuatorState t = c.At(1.0);
  EXPECT_DOUBLE_EQ(t.area_a, 25.0);
  EXPECT_DOUBLE_EQ(t.area_b, 25.0);
  EXPECT_DOUBLE_EQ(t.volume_a, 2.5 + 25.0 * 2.5);  // dead + A (half stroke + y)
  EXPECT_DOUBLE_EQ(t.volume_b, 2.5 + 25.0 * 0.5);
  EXPECT_NEAR(c.StrokeLimit(), 1.6, 1e-12);

  std::string error;
  cyl.dead_volume = 0.0;
  EXPECT_FALSE(cyl.IsValid(&error));
}

}  // namespace
}  // namespace railopt::pneumatic
