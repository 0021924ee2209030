#include <railopt/pneumatic/valve.h>

#include <gtest/gtest.h>

namespace railopt::pneumatic {
namespace {

ValveOptions Options(double max_area) {
  ValveOptions o;
  o.max_area = max_area;
  return o;
}

TEST(ValveTest, SpoolSaturatesAndRoutesFlows) {
  const ServoValve valve(Options(0.1), SupplyConditions(), GasProperties(), Failure::kNone);
  const ValveFlows f = valve.Flows(0.5, 117.2, 117.2);
  EXPECT_DOUBLE_EQ(f.area, 0.1);
  EXPECT_GT(f.w_a, 0.0);  // a fills from the supply
  EXPECT_LT(f.w_b, 0.0);  // b exhausts
  EXPECT_DOUBLE_EQ(f.supply, f.w_a);
  const ValveFlows r = valve.Flows(-0.5, 117.2, 117.2);
  EXPECT_DOUBLE_EQ(r.area, -0.1);
  EXPECT_DOUBLE_EQ(r.w_a, f.w_b);  // symmetric valve
  EXPECT_DOUBLE_EQ(r.w_b, f.w_a);
  const ValveFlows z = valve.Flows(0.0, 117.2, 117.2);
  EXPECT_EQ(z.w_a, 0.0);
  EXPECT_EQ(z.supply, 0.0);
}

TEST(ValveTest, FailureStatesOverrideTheCommand) {
  const SupplyConditions s;
  const GasProperties g;
  const ValveOptions o = Options(0.11);
  const ValveFlows closed = ServoValve(o, s, g, Failure::kClosed).Flows(0.05, 100, 120);
  EXPECT_EQ(closed.w_a, 0.0);
  EXPECT_EQ(closed.w_b, 0.0);
  const ValveFlows supply = ServoValve(o, s, g, Failure::kSupply).Flows(-0.05, 100, 120);
  EXPECT_GT(supply.w_a, 0.0);
  EXPECT_GT(supply.w_b, 0.0);
  EXPECT_GT(supply.w_a, supply.w_b);  // lower pressure fills faster
  const ValveFlows atm = ServoValve(o, s, g, Failure::kAtmosphere).Flows(0.05, 100, 120);
  EXPECT_LT(atm.w_a, 0.0);
  EXPECT_LT(atm.w_b, 0.0);
  EXPECT_EQ(atm.supply, 0.0);
  const ValveFlows split = ServoValve(o, s, g, Failure::kSplit).Flows(-0.05, 100, 120);
  EXPECT_DOUBLE_EQ(split.area, 0.11);
  EXPECT_GT(split.w_a, 0.0);
  EXPECT_LT(split.w_b, 0.0);
}

TEST(ValveTest, BangBangChangesOncePerSwitchTime) {
  BangBangValve dwell(0.01, 5.0, /*clocked=*/false);
  EXPECT_EQ(dwell.Update(0.000, 100.0), 1);
  EXPECT_EQ(dwell.Update(0.005, -100.0), 1);  // too soon after the change
  EXPECT_EQ(dwell.Update(0.010, -100.0), -1);
  EXPECT_EQ(dwell.Update(0.021, 1.0), 0);  // inside the dead zone: closes
  BangBangValve clocked(0.01, 0.0, /*clocked=*/true);
  EXPECT_EQ(clocked.Update(0.000, 1.0), 1);
  EXPECT_EQ(clocked.Update(0.004, -1.0), 1);
  EXPECT_EQ(clocked.Update(0.010, -1.0), -1);  // on the clock tick
  EXPECT_EQ(clocked.Update(0.015, 1.0), -1);
  EXPECT_EQ(clocked.Update(0.0205, 1.0), 1);
  BangBangValve free_running(0.0, 0.0);
  EXPECT_EQ(free_running.Update(0.0, 1.0), 1);
  EXPECT_EQ(free_running.Update(0.0005, -1.0), -1);  // every sample
}

TEST(ValveTest, PressureFeedbackUsesNominalArea) {
  EXPECT_DOUBLE_EQ(MeasuredForce(ForceFeedback::kLoadCell, 123.0, 120.0, 110.0, 25.7), 123.0);
  EXPECT_DOUBLE_EQ(MeasuredForce(ForceFeedback::kPressure, 123.0, 120.0, 110.0, 25.7), 257.0);
}

TEST(ValveTest, OptionsValidation) {
  std::string error;
  ValveOptions o;
  EXPECT_TRUE(o.IsValid(&error));
  o.max_area = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  SupplyConditions s;
  s.supply_pressure = 10.0;
  EXPECT_FALSE(s.IsValid(&error));
}

}  // namespace
}  // namespace railopt::pneumatic
