#include <railopt/pneumatic/orifice_flow.h>

#include <cmath>

#include <gtest/gtest.h>

namespace railopt::pneumatic {
namespace {

TEST(OrificeFlowTest, ConstantsMatchSection44b) {
  const OrificeFlow flow;  // k = 1.4, R = 2.47e5, g = 386
  // Printed to three digits: c1 = 2.06, c2 = 0.532, critical ratio 0.528.
  EXPECT_NEAR(flow.c1(), 2.06, 0.006);
  EXPECT_NEAR(flow.c2(), 0.532, 0.0006);
  EXPECT_NEAR(flow.critical_ratio(), 0.528, 0.0005);
}

TEST(OrificeFlowTest, ChokedFlowValue) {
  const OrificeFlow flow;
  // Choked: W = A c2 Pu / sqrt(Tu), independent of Pd.
  const double expected = 0.1 * flow.c2() * 144.7 / std::sqrt(530.0);
  EXPECT_NEAR(flow.WeightFlow(0.1, 144.7, 14.7, 530.0), expected, 1e-15);
  EXPECT_NEAR(flow.WeightFlow(0.1, 144.7, 50.0, 530.0), expected, 1e-15);
  EXPECT_NEAR(expected, 0.1 * 0.532 * 144.7 / 23.0217, 2e-4);
}

TEST(OrificeFlowTest, ContinuousAtTheCriticalRatio) {
  const OrificeFlow flow;
  const double rc = flow.critical_ratio();
  EXPECT_NEAR(flow.F1(rc * (1 + 1e-9)), 1.0, 1e-6);
  const double below = flow.WeightFlow(1.0, 100.0, 100.0 * rc * (1 - 1e-9), 530.0);
  const double above = flow.WeightFlow(1.0, 100.0, 100.0 * rc * (1 + 1e-9), 530.0);
  EXPECT_NEAR(below, above, 1e-7 * below);
  // With the square root of FLOW, not the printed 4.4.11 without it.
  EXPECT_NEAR(flow.F1(0.81), 0.81, 0.01);
}

TEST(OrificeFlowTest, MonotoneAndZeroAtEqualPressures) {
  const OrificeFlow flow;
  EXPECT_EQ(flow.WeightFlow(0.1, 100.0, 100.0, 530.0), 0.0);
  double previous = 0.0;
  for (double pd = 99.0; pd > 10.0; pd -= 1.0) {
    const double w = flow.WeightFlow(0.1, 100.0, pd, 530.0);
    EXPECT_GE(w, previous - 1e-15);
    previous = w;
  }
  EXPECT_EQ(flow.WeightFlow(0.0, 100.0, 14.7, 530.0), 0.0);
}

TEST(OrificeFlowTest, DirectionSymmetry) {
  const OrificeFlow flow;
  for (double pd : {20.0, 60.0, 90.0, 99.9}) {
    EXPECT_DOUBLE_EQ(flow.WeightFlow(0.05, pd, 100.0, 530.0),
                     -flow.WeightFlow(0.05, 100.0, pd, 530.0));
  }
}

TEST(OrificeFlowTest, Iso6358AgreesWith4410ForMatchingCAndB) {
  const OrificeFlow flow;
  const double rho0 = 14.7 / (2.47e5 * 530.0);
  IsoValve iso;
  iso.reference_density = rho0;
  iso.reference_temperature = 530.0;
  iso.critical_ratio = flow.critical_ratio();
  iso.sonic_conductance = SonicConductanceForArea(flow, 0.1, rho0, 530.0);
  // Choked: identical by construction of C.
  EXPECT_NEAR(IsoWeightFlow(iso, 386.0, 144.7, 14.7, 530.0),
              flow.WeightFlow(0.1, 144.7, 14.7, 530.0), 1e-12);
  // Subsonic: the ISO ellipse approximates the isentropic curve within 2 % of the
  // choked flow (a known property of the 4.4.11 shape for b = r_crit).
  const double choked = flow.WeightFlow(0.1, 144.7, 14.7, 530.0);
  for (double r = 0.55; r < 1.0; r += 0.05) {
    EXPECT_NEAR(IsoWeightFlow(iso, 386.0, 144.7, 144.7 * r, 530.0),
                flow.WeightFlow(0.1, 144.7, 144.7 * r, 530.0), 0.02 * choked)
        << "r = " << r;
  }
  EXPECT_DOUBLE_EQ(IsoWeightFlow(iso, 386.0, 50.0, 100.0, 530.0),
                   -IsoWeightFlow(iso, 386.0, 100.0, 50.0, 530.0));
}

TEST(OrificeFlowTest, GeneralExponentPathAgreesWithAirFastPath) {
  GasProperties almost = GasProperties();
  almost.k = 1.4 + 1e-12;  // takes the general pow() path
  const OrificeFlow fast, general(almost);
  for (double r : {0.6, 0.8, 0.95, 0.999}) {
    EXPECT_NEAR(fast.WeightFlow(0.1, 100.0, 100.0 * r, 530.0),
                general.WeightFlow(0.1, 100.0, 100.0 * r, 530.0), 1e-9);
  }
}

}  // namespace
}  // namespace railopt::pneumatic

namespace railopt::pneumatic {
namespace {

TEST(OrificeFlowTest, FastSeventhRootIsAccurateOverTheSubsonicRange) {
  const OrificeFlow flow;
  const double rc = flow.critical_ratio();
  for (double r = rc + 1e-6; r < 1.0; r += 0.0001) {
    const double exact = std::pow(r, 5.0 / 7.0) * std::sqrt(1.0 - std::pow(r, 2.0 / 7.0));
    // 1e-11 of the choked value c2 = 0.53: the piecewise root is good to 4e-15
    // relative (every piece edge is crossed at this step), amplified up to ~1e3
    // near r = 1 by the square root of 1 - r^(2/7).
    EXPECT_NEAR(flow.WeightFlow(1.0, 1.0, r, 1.0), flow.c1() * exact, 1e-11) << r;
  }
}

}  // namespace
}  // namespace railopt::pneumatic
