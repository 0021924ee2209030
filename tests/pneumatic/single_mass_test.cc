#include <railopt/pneumatic/single_mass.h>
#include <railopt/pneumatic/statistics.h>

#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace railopt::pneumatic {
namespace {

TEST(StatisticsTest, BlockColumnsEqualSeparateRunningStatsExactly) {
  // The simulation feeds its eleven statistics as one block; each column must
  // be the RunningStats of the same samples, bit for bit (same operations in
  // the same order), peaks included.
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.5, 2.0);
  RunningStatsBlock<3> block;
  PeakBlock<3> peaks;
  std::array<RunningStats, 3> separate;
  std::array<PeakTracker, 3> separate_peaks;
  for (int i = 0; i < 1000; ++i) {
    const std::array<double, 3> x = {normal(rng), 1e3 + normal(rng), -1e-3 * normal(rng)};
    block.Add(x);
    peaks.Add(x);
    for (size_t j = 0; j < 3; ++j) {
      separate[j].Add(x[j]);
      separate_peaks[j].Add(x[j]);
    }
  }
  EXPECT_EQ(block.count(), 1000);
  for (size_t j = 0; j < 3; ++j) {
    const RunningStats c = block.Column(j);
    EXPECT_EQ(c.count(), separate[j].count());
    EXPECT_EQ(c.Mean(), separate[j].Mean());
    EXPECT_EQ(c.Rms(), separate[j].Rms());
    EXPECT_EQ(c.RootMeanSquare(), separate[j].RootMeanSquare());
    EXPECT_EQ(c.PeakAbs(), separate[j].PeakAbs());
    EXPECT_EQ(peaks.PeakAbs(j), separate_peaks[j].PeakAbs());
  }
}

TEST(StatisticsTest, OverflowedSumsAreNotFiniteRatherThanZero) {
  // Samples whose squares overflow (a diverging run): the sum of squares is
  // inf and sum2 - sum^2/n is inf - inf. That is no zero rms; it must stay not
  // finite so that the model reports a non-finite metric.
  RunningStats s;
  for (double x : {1.0, 1e200, -3e200, 2e200}) s.Add(x);
  EXPECT_FALSE(std::isfinite(s.Rms()));
  EXPECT_FALSE(std::isfinite(s.RootMeanSquare()));
  // A constant series is still exactly 0.
  RunningStats c;
  for (int i = 0; i < 10; ++i) c.Add(0.1);
  EXPECT_EQ(c.Rms(), 0.0);
}

SingleMassOptions Passive() {
  SingleMassOptions o;
  o.mode = ActuatorMode::kPassive;
  o.cv = 0.0;
  o.ca = 0.0;
  return o;
}

TEST(SingleMassTest, PassiveIntegratorsAgree) {
  SingleMassOptions o = Passive();
  o.integrator = IntegratorKind::kDysysRk4;
  const SingleMassResult dysys = SimulateSingleMass(o);
  o.integrator = IntegratorKind::kAdaptive;
  const SingleMassResult adaptive = SimulateSingleMass(o);
  o.integrator = IntegratorKind::kRk4;
  const SingleMassResult rk4 = SimulateSingleMass(o);
  ASSERT_TRUE(dysys.ok && adaptive.ok && rk4.ok);
  EXPECT_NEAR(rk4.accel.Rms(), adaptive.accel.Rms(), 1e-6);
  // The held truck input of the sampled structure costs a little accuracy.
  EXPECT_NEAR(dysys.accel.Rms(), adaptive.accel.Rms(), 0.005 * adaptive.accel.Rms());
  EXPECT_EQ(dysys.accel.count(), 12601);  // N = steps + 1 samples, as AIRMASS.FOR
  EXPECT_GT(adaptive.integration.rejected_steps + adaptive.integration.accepted_steps, 10);
}

TEST(SingleMassTest, PassiveSteadyStateMatchesTransferFunction) {
  // Linear passive system: after the transient, the carbody response to each sine
  // has the gain |k + i w c| / |k - m w^2 + i w c|. A long run with a single sine.
  SingleMassOptions o = Passive();
  o.input.amplitude = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  o.input.fortran_pi = false;
  o.duration = 40.0;
  o.peak_after = 30.0;
  o.dt = 0.001;
  o.integrator = IntegratorKind::kRk4;
  const SingleMassResult r = SimulateSingleMass(o);
  ASSERT_TRUE(r.ok);
  const double w = 2.0 * 3.14159265358979 * 1.26;
  const double num = std::hypot(2500.0, w * 200.0);
  const double den = std::hypot(2500.0 - 100.0 * w * w, w * 200.0);
  // Peak of the carbody displacement after 30 s (transient e^{-1.0 t} is gone):
  // the peak of the settled stroke is |1 - H| but the accel peak is w^2 |H|.
  EXPECT_NEAR(r.settled_accel.PeakAbs() * 386.0, w * w * num / den, 1e-3 * w * w * num / den);
}

TEST(SingleMassTest, SampledRk4ConvergesToTheContinuousModel) {
  SingleMassOptions o;
  o.kf = 0.0003;
  o.integrator = IntegratorKind::kAdaptive;
  o.adaptive.rtol = 1e-8;
  o.adaptive.atol = 1e-9;
  const double reference = SimulateSingleMass(o).accel.Rms();
  o.integrator = IntegratorKind::kDysysRk4;
  o.dt = 0.001;
  const double coarse = std::abs(SimulateSingleMass(o).accel.Rms() - reference);
  o.dt = 0.00025;
  const double fine = std::abs(SimulateSingleMass(o).accel.Rms() - reference);
  EXPECT_LT(fine, coarse);
  EXPECT_LT(fine, 0.01 * reference);
}

TEST(SingleMassTest, ClosedValvesSealTheChambers) {
  // Closed failure with isothermal chambers: the air mass P V/(R T) of each chamber
  // is conserved, so P_a V_a stays at its initial value at every sample.
  SingleMassOptions o;
  o.failure = Failure::kClosed;
  o.polytropic_n = 1.0;
  o.integrator = IntegratorKind::kAdaptive;
  o.adaptive.rtol = 1e-9;
  o.record_trace = true;
  const SingleMassResult r = SimulateSingleMass(o);
  ASSERT_TRUE(r.ok);
  const auto& stroke = r.trace.data[4];
  const auto& pa = r.trace.data[5];
  // The run starts at the stroke -y_t(0) (y_c = 0, as AIRMASS.FOR), not at zero.
  const double pv0 = pa[0] * (150.0 + 27.3 * stroke[0]);
  double worst = 0.0;
  for (size_t i = 0; i < pa.size(); ++i) {
    worst = std::max(worst, std::abs(pa[i] * (150.0 + 27.3 * stroke[i]) / pv0 - 1.0));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(r.supply_flow.Mean(), 0.0);
}

TEST(SingleMassTest, ExcessiveStrokeIsAnInfeasibleDesignNotACrash) {
  SingleMassOptions o;
  o.geometry.kind = ActuatorKind::kCylinder;
  o.geometry.dead_volume = 0.5;
  o.geometry.cylinder_half_stroke = 0.2;  // far below the ~1.5 in strokes of the input
  o.input.scale = 3.0;
  const SingleMassResult r = SimulateSingleMass(o);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.infeasible);
  EXPECT_FALSE(r.reason.empty());
}

}  // namespace
}  // namespace railopt::pneumatic
