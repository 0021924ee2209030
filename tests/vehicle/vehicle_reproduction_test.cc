// Reproduction of thesis chapters 2.4 and 3 (Tables 2.4.1, 3.4.1-3.4.5,
// Figure 2.4.2 text). Each check states the thesis value, the tolerance and its
// reason. Rows the model does not reproduce are checked for the discrepancy we
// documented (docs/vehicle.md, results/vehicle-reproduction.md), so that a
// change in the physics that moves them is noticed; they are not "passes".
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "table_2_4_1.h"

#include "test_constants.h"
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

Evaluation RunCase(double mph, bool active, Actuator::Kind kind, double bw,
                   double cv_lb_s_ft = 9000, double ca_lb_s2_ft = 400) {
  VehicleDesign d;
  d.speed_in_per_s = mph * kMph;
  d.local_control = active;
  d.cv = cv_lb_s_ft / 12.0;
  d.ca = ca_lb_s2_ft / 12.0;
  d.actuator.kind = kind;
  d.actuator.bandwidth_hz = bw;
  d.compute_critical_speed = false;
  return VehicleModel::EvaluateDesign(d, {});
}

void ExpectPct(double value, double thesis, double pct, const char* what) {
  EXPECT_NEAR(value / thesis - 1.0, 0.0, pct / 100.0)
      << what << ": model " << value << " thesis " << thesis;
}

TEST(VehicleReproductionTest, CriticalSpeeds) {
  // 2 %: the thesis quotes 3 digits, the search resolves 0.05 mph; an
  // independent reconstruction reached 1.5 %. (Model: 314.3 and 194.5 mph.)
  const CriticalSpeedResult t241 = CriticalSpeed(Table241(), {}, 0, 0, {}, {});
  ASSERT_TRUE(t241.found);
  ExpectPct(t241.speed_mph, 310.0, 2.0, "Table 2.4.1 critical speed");
  const CriticalSpeedResult t341 = CriticalSpeed(VehicleParameters{}, {}, 0, 0, {}, {});
  ASSERT_TRUE(t341.found);
  ExpectPct(t341.speed_mph, 197.0, 2.0, "Table 3.4.1 critical speed");
}

TEST(VehicleReproductionTest, PrintedF33MakesTheBaselineUnstableAt54To74Mph) {
  // Issue: f33 = 8.0e6 lb (as printed) gives an instability window at 54-74
  // mph, contradicting the stated 310 mph; 1.0e6 (half Kalker, like f11, f12,
  // f22 of the same table) gives 310. Checked at 60 (inside) and 40, 80 (outside).
  VehicleParameters q = Table241();
  q.f33 = 8.0e6;
  auto abscissa = [&](double mph) {
    return SpectralAbscissa(StateMatrix(AssembleLateral(q, mph * kMph), {}, {}));
  };
  EXPECT_GT(abscissa(60.0), 0.0);
  EXPECT_LT(abscissa(40.0), 0.0);
  EXPECT_LT(abscissa(80.0), 0.0);
}

TEST(VehicleReproductionTest, RollRateCreepOnStatesMovesCriticalSpeed) {
  // Issue pitfall: without the roll-rate creep on the states the Table 3.4.1
  // critical speed drops from ~194 to ~188 mph (1 mph: the quoted figures).
  ModelOptions o;
  o.roll_rate_creep_on_states = false;
  const CriticalSpeedResult r = CriticalSpeed(VehicleParameters{}, o, 0, 0, {}, {});
  EXPECT_NEAR(r.speed_mph, 188.0, 1.0);
  EXPECT_NEAR(CriticalSpeed(VehicleParameters{}, {}, 0, 0, {}, {}).speed_mph, 194.0, 1.0);
}

TEST(VehicleReproductionTest, PassiveAt100And110Mph) {
  // Tables 3.4.2/3.4.4 (passive row .0692 g, .559 in) and 3.4.5 (.075, .58):
  // 1 % for the 3-digit values, 1.5 % for the 2-digit 110 mph ones (rounding
  // alone is up to 0.9 %).
  const Evaluation p100 = RunCase(100, false, Actuator::Kind::kIdeal, 0);
  ASSERT_TRUE(p100.ok()) << p100.reason;
  ExpectPct(p100.metrics.Get("rms_front_accel_g"), 0.0692, 1.0, "passive front accel 100 mph");
  ExpectPct(p100.metrics.Get("rms_rear_stroke_in"), 0.559, 1.0, "passive rear stroke 100 mph");
  const Evaluation p110 = RunCase(110, false, Actuator::Kind::kIdeal, 0);
  ASSERT_TRUE(p110.ok());
  ExpectPct(p110.metrics.Get("rms_front_accel_g"), 0.075, 1.5, "passive front accel 110 mph");
  ExpectPct(p110.metrics.Get("rms_rear_stroke_in"), 0.58, 1.5, "passive rear stroke 110 mph");
}

// An ideal-actuator row of Tables 3.4.3-3.4.4 at 100 mph: the thesis values
// of the row and how far above them the model's stroke and force may lie.
struct IdealRow {
  const char* name;  // for the messages
  double cv_lb_s_ft, ca_lb_s2_ft;
  double accel_g, power_kw;    // reproduced within 2 %
  double stroke_in, force_lb;  // NOT reproduced: the model lies above them
  double excess;               // by less than this fraction
};

void ExpectIdealRow(const IdealRow& row) {
  const Evaluation e =
      RunCase(100, true, Actuator::Kind::kIdeal, 0, row.cv_lb_s_ft, row.ca_lb_s2_ft);
  ASSERT_TRUE(e.ok());
  const std::string name = row.name;
  ExpectPct(e.metrics.Get("rms_front_accel_g"), row.accel_g, 2.0, (name + " accel").c_str());
  ExpectPct(e.metrics.Get("avg_power_kw"), row.power_kw, 2.0, (name + " power").c_str());
  const double stroke = e.metrics.Get("rms_rear_stroke_in") / row.stroke_in - 1.0;
  const double force = e.metrics.Get("rms_front_actuator_force_lb") / row.force_lb - 1.0;
  EXPECT_GT(stroke, 0.0) << name;
  EXPECT_LT(stroke, row.excess) << name;
  EXPECT_GT(force, 0.0) << name;
  EXPECT_LT(force, row.excess) << name;
}

TEST(VehicleReproductionTest, IdealActuatorLocalControllerAt100Mph) {
  // Table 3.4.4 ideal row (gains 9000 lb-s/ft, 400 lb-s^2/ft): acceleration
  // and power reproduced within 2 % (reconstruction: 1.2 %). NOT reproduced:
  // stroke +6 %, force +8 % above the thesis (as the independent
  // reconstruction found, 6-17 % high). The band [0, +15 %] brackets the
  // documented discrepancy.
  ExpectIdealRow({"ideal front", 9000, 400, 0.0346, 3.28, 0.479, 500.0, 0.15});
}

TEST(VehicleReproductionTest, Table343IdealRow) {
  // Gains 12000 lb-s/ft, 1000 lb-s^2/ft, ideal actuator: acceleration and power
  // within 2 %; stroke (+9 %) and force (+16 %) NOT reproduced (band 0..+20 %).
  ExpectIdealRow({"T3.4.3 ideal", 12000, 1000, 0.0244, 3.97, 0.505, 566.0, 0.2});
}

TEST(VehicleReproductionTest, BandLimitedRowsGoTheCausalWayNotTheTablesWay) {
  // Table 3.4.4: as the bandwidth drops from 20 to 5 Hz the thesis' acceleration
  // FALLS below the ideal value (.0346 -> .0320) while stroke rises. A causal
  // first-order lag on the whole command makes acceleration RISE monotonically
  // and stroke FALL (the way of the thesis' own Table 4.5.4). Not reproduced;
  // this test pins the causal trend.
  double last_accel =
      RunCase(100, true, Actuator::Kind::kIdeal, 0).metrics.Get("rms_front_accel_g");
  double last_stroke =
      RunCase(100, true, Actuator::Kind::kIdeal, 0).metrics.Get("rms_rear_stroke_in");
  for (double bw : {20.0, 10.0, 5.0, 3.0, 2.0, 1.0}) {
    const Evaluation e = RunCase(100, true, Actuator::Kind::kLag1, bw);
    ASSERT_TRUE(e.ok()) << bw;
    EXPECT_GT(e.metrics.Get("rms_front_accel_g"), last_accel) << bw;
    EXPECT_LT(e.metrics.Get("rms_rear_stroke_in"), last_stroke) << bw;
    last_accel = e.metrics.Get("rms_front_accel_g");
    last_stroke = e.metrics.Get("rms_rear_stroke_in");
  }
}

TEST(VehicleReproductionTest, ConjugatedLagFollowsTable344sAccelerationTrend) {
  // Hypothesis (model.conjugated_lag): a sign slip j w -> -j w in the thesis'
  // lag, i.e. a phase lead. Its accelerations lie BELOW the ideal value at
  // 5-20 Hz, as Table 3.4.4's do, and within 7 % of every printed one
  // (observed 1.4-6.4 %); its stroke rises as the bandwidth falls, as the
  // table's does. Diagnostic: the causal lag stays the model's default.
  const double ideal =
      RunCase(100, true, Actuator::Kind::kIdeal, 0).metrics.Get("rms_front_accel_g");
  const struct {
    double bw, accel_g;
  } rows[] = {{20, 0.0331}, {10, 0.0323}, {5, 0.0320}, {3, 0.0333}, {2, 0.0357}, {1, 0.0424}};
  double last_stroke = 0.0;
  for (const auto& row : rows) {
    VehicleDesign d;
    d.speed_in_per_s = 100 * kMph;
    d.local_control = true;
    d.cv = 9000 / 12.0;
    d.ca = 400 / 12.0;
    d.actuator.kind = Actuator::Kind::kLag1;
    d.actuator.bandwidth_hz = row.bw;
    d.actuator.conjugated = true;
    d.compute_critical_speed = false;
    const Evaluation e = VehicleModel::EvaluateDesign(d, {});
    ASSERT_TRUE(e.ok()) << e.reason;
    const double accel = e.metrics.Get("rms_front_accel_g");
    ExpectPct(accel, row.accel_g, 7.0, "conjugated-lag accel");
    if (row.bw >= 5) {
      EXPECT_LT(accel, ideal) << row.bw;
    }
    EXPECT_GT(e.metrics.Get("rms_rear_stroke_in"), last_stroke) << row.bw;
    last_stroke = e.metrics.Get("rms_rear_stroke_in");
  }
}

TEST(VehicleReproductionTest, SecondaryModesNearOneHertzAt60And80Mph) {
  // Section 2.4 / Figure 2.4.2: the secondary lateral modes of the test car
  // near 1 Hz at 60 and 80 mph. Criterion: a carbody-lateral-dominated mode in
  // 0.8-1.5 Hz ("near 1 Hz", the text gives no more digits).
  for (double mph : {60.0, 80.0}) {
    const auto modes = *OscillatoryModes(AssembleLateral(Table241(), mph * kMph), {}, {}, 10.0);
    bool found = false;
    for (const Mode& m : modes)
      if (m.dominant_dof == kYc && m.natural_frequency_hz > 0.8 && m.natural_frequency_hz < 1.5)
        found = true;
    EXPECT_TRUE(found) << mph;
  }
}

TEST(VehicleReproductionTest, SoftPrimaryKinematicModeNearThreeHertz) {
  // Section 2.4: effective conicity and a soft primary (k = 170000 lb/ft, c =
  // 800 lb-s/ft) put the kinematic mode at 3.0 Hz at 80 mph. The printed
  // conicity "0.01" cannot raise a kinematic frequency (it scales ~sqrt(lambda));
  // read as 0.1 the lowest truck-dominated mode is at 2.89 Hz. 5 %: the thesis
  // reads the value off a plot.
  VehicleParameters q = Table241();
  q.conicity = 0.1;
  q.kpy = q.kpx = 170000 / 12.0;
  q.cpy = q.cpx = 800 / 12.0;
  const auto modes = *OscillatoryModes(AssembleLateral(q, 80 * kMph), {}, {}, 10.0);
  double f_kin = 0.0;
  for (const Mode& m : modes)
    if (m.dominant_dof != kYc && m.dominant_dof != kPsiC && m.dominant_dof != kPhiC) {
      f_kin = m.natural_frequency_hz;
      break;
    }
  ExpectPct(f_kin, 3.0, 5.0, "soft-primary kinematic frequency");
}

}  // namespace
}  // namespace railopt::vehicle
