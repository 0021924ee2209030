// Sizing figures of sections 3.5, 4.5a and 5.5 from their equations. Each
// tolerance is the rounding of the printed figure unless stated.
#include <railopt/pneumatic/sizing.h>

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <railopt/core/error.h>
#include <railopt/model/model_registry.h>
#include <railopt/pneumatic/pneumatic_models.h>

namespace railopt::pneumatic {
namespace {

TEST(SizingTest, NominalPressureRatio) {
  const OrificeFlow flow;
  const double pv = NominalChamberPressure(flow, 144.7, 14.7);
  EXPECT_NEAR(pv / 144.7, 0.81, 0.005);  // "0.81" read from Figure 4.4.6
  EXPECT_NEAR(pv, 117.2, 0.8);           // "102.5 psig", Table 4.5.1's 117.2 psia
  // The exhaust leak is choked there, so eq 4.5.4 holds: r = f1(r).
  EXPECT_NEAR(flow.F1(pv / 144.7), pv / 144.7, 1e-9);
}

TEST(SizingTest, PistonAreaAccumulatorAndValveResistance) {
  EXPECT_NEAR(PistonArea(3000.0, 0.9, 130.0), 25.6, 0.05);  // "25 square inches"
  const double dv = DisplacedVolume(3.0, 2.0, 25.0, 1.5);
  EXPECT_DOUBLE_EQ(dv, 450.0);                                          // eq 4.5.5, "450 in^3"
  EXPECT_NEAR(AccumulatorVolume(117.2, 10.0, dv) / 1728.0, 3.0, 0.06);  // "3 cubic feet"
  EXPECT_NEAR(ValveResistance(0.05, 18.0, 60.0), 0.17, 0.004);          // "0.17 psi/(in^3/s)"
}

TEST(SizingTest, CompressorWorkAndPower) {
  const double R = 2.48e5, T = 530.0;  // the values of section 4.5a
  const double w_iso = SpecificWorkIsothermal(R, T, 14.7, 144.7);
  const double w_adi = SpecificWorkAdiabatic(1.4, R, T, 14.7, 144.7);
  EXPECT_NEAR(SpecificWorkHpSecPerLbm(w_iso), 118.0, 0.5);
  EXPECT_NEAR(SpecificWorkHpSecPerLbm(w_adi), 166.0, 0.6);
  // 0.115 lbm/s per truck, two trucks: "27 to 38 horsepower" per car.
  EXPECT_NEAR(2.0 * CompressorPowerHp(0.115, w_iso), 27.0, 0.5);
  EXPECT_NEAR(2.0 * CompressorPowerHp(0.115, w_adi), 38.0, 0.5);
  // Free air: 0.115 lbm/s is "92 ft^3/min" (Table 5.2.1).
  EXPECT_NEAR(FreeAirFlowCfm(0.115, 2.47e5, 530.0, 14.7), 92.0, 0.5);
  // Eq 5.5.6: 268 and 378 psi.
  EXPECT_NEAR(PowerCoefficientIsothermal(117.2, 14.7, 144.7), 268.0, 0.5);
  EXPECT_NEAR(PowerCoefficientAdiabatic(1.4, 117.2, 14.7, 144.7), 378.0, 0.5);
}

// Section 5.5's "1.85 to 2.61 times": the pneumatic coefficients over the hydraulic
// one, which is P_s - P_i (eq 5.5.5, 130 psi) by default and P_s absolute (the printed
// 145 psi) with sizing.hydraulic_power_pressure = "supply".
Metrics SizingMetrics(const std::string& hydraulic_pressure) {
  const auto model = MakeModel("pneumatic-sizing");
  ParameterSet p(&model->schema());
  p.Set("sizing.hydraulic_power_pressure", hydraulic_pressure, SourceLocation{});
  model->Validate(p);
  const Evaluation e = model->Evaluate(p, EvaluationOptions());
  EXPECT_TRUE(e.ok()) << e.reason;
  return e.metrics;
}

TEST(SizingTest, HydraulicPowerRatioFollowsTheChosenPressure) {
  const Metrics drop = SizingMetrics("drop");
  const Metrics supply = SizingMetrics("supply");
  EXPECT_DOUBLE_EQ(*drop.Find("power_coefficient_hydraulic_psi"), 130.0);
  EXPECT_DOUBLE_EQ(*supply.Find("power_coefficient_hydraulic_psi"), 144.7);
  for (const Metrics* m : {&drop, &supply}) {
    EXPECT_DOUBLE_EQ(
        *m->Find("hydraulic_power_ratio_isothermal"),
        *m->Find("power_coefficient_isothermal_psi") / *m->Find("power_coefficient_hydraulic_psi"));
    EXPECT_DOUBLE_EQ(
        *m->Find("hydraulic_power_ratio_adiabatic"),
        *m->Find("power_coefficient_adiabatic_psi") / *m->Find("power_coefficient_hydraulic_psi"));
  }
  EXPECT_NEAR(*supply.Find("hydraulic_power_ratio_isothermal"), 1.85, 0.01);
  EXPECT_NEAR(*supply.Find("hydraulic_power_ratio_adiabatic"), 2.61, 0.01);
  EXPECT_NEAR(*drop.Find("hydraulic_power_ratio_isothermal"), 2.06, 0.01);
}

TEST(SizingTest, UnknownHydraulicPowerPressureIsAUserError) {
  const auto model = MakeModel("pneumatic-sizing");
  ParameterSet p(&model->schema());
  EXPECT_THROW(p.Set("sizing.hydraulic_power_pressure", std::string("gauge"), SourceLocation{}),
               UserError);
}

}  // namespace
}  // namespace railopt::pneumatic
