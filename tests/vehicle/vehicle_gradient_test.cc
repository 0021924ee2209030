// Exact gain gradients of the vehicle model against central finite
// differences of the model's own metrics (Evaluate(), which takes the modal
// path: the gradient differentiates the direct solve, equal to rounding).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <railopt/vehicle/vehicle_model.h>

#include <gtest/gtest.h>
#include "test_constants.h"

namespace railopt::vehicle {
namespace {

const std::vector<std::string> kMetrics = {"rms_front_accel_g",
                                           "rms_rear_accel_g",
                                           "rms_cg_accel_g",
                                           "rms_front_stroke_in",
                                           "rms_rear_stroke_in",
                                           "rms_front_actuator_force_lb",
                                           "rms_rear_actuator_force_lb",
                                           "avg_power_kw",
                                           "rms_yaw_accel_rad_s2",
                                           "rms_roll_accel_rad_s2",
                                           "rms_front_actuator_velocity_ft_s",
                                           "rms_rear_actuator_velocity_ft_s"};

// A locally controlled design; the parameter sets of every test share one
// schema, which outlives them all.
ParameterSet Design(const std::string& dynamics, double bandwidth_hz, double cv_lb_s_ft,
                    double ca_lb_s2_ft) {
  static const VehicleModel schema_model;
  ParameterSet ps(&schema_model.schema());
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", dynamics, kHere);
  ps.Set("actuator.bandwidth_hz", bandwidth_hz, kHere);
  ps.Set("control.cv", cv_lb_s_ft, kHere);
  ps.Set("control.ca", ca_lb_s2_ft, kHere);
  ps.Set("solver.compute_critical_speed", false, kHere);  // not differentiated; saves time
  return ps;
}

// Checks every metric's gradient against a central difference and returns the
// worst relative disagreement.
double CheckAgainstFiniteDifferences(const ParameterSet& ps) {
  VehicleModel model;
  const std::vector<std::string> keys = {"control.cv", "control.ca"};
  std::vector<std::vector<double>> jac;
  EXPECT_TRUE(model.MetricGradients(ps, keys, kMetrics, &jac));
  if (jac.size() != kMetrics.size()) return 1.0;
  const Evaluation base = model.Evaluate(ps, EvaluationOptions{});
  EXPECT_TRUE(base.ok()) << base.reason;
  double worst = 0.0;
  for (size_t j = 0; j < keys.size(); ++j) {
    const double p = ps.Real(keys[j]);
    // Step 1e-4 relative: the central difference's truncation error is
    // ~(h/p)^2 ~ 1e-8 relative and its rounding error ~1e-13 / 1e-4 ~ 1e-9
    // (metrics are reproducible to ~1e-13), both far below the 1e-5 tolerance.
    const double h = 1e-4 * std::abs(p);
    ParameterSet plus = ps, minus = ps;
    plus.Set(keys[j], p + h, kHere);
    minus.Set(keys[j], p - h, kHere);
    const Evaluation ep = model.Evaluate(plus, EvaluationOptions{});
    const Evaluation em = model.Evaluate(minus, EvaluationOptions{});
    EXPECT_TRUE(ep.ok() && em.ok());
    for (size_t i = 0; i < kMetrics.size(); ++i) {
      const double fd = (ep.metrics.Get(kMetrics[i]) - em.metrics.Get(kMetrics[i])) / (2.0 * h);
      const double exact = jac[i][j];
      // Relative to the derivative, with a floor at 1 % of the metric's
      // logarithmic sensitivity scale m/p: a derivative that nearly vanishes
      // (a metric near its optimum in one gain) is compared on that scale.
      const double scale =
          std::max(std::abs(exact), 1e-2 * std::abs(base.metrics.Get(kMetrics[i])) / std::abs(p));
      const double rel = std::abs(exact - fd) / scale;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-5) << kMetrics[i] << " d/d " << keys[j] << ": exact " << exact << " fd "
                           << fd;
    }
  }
  return worst;
}

// The check of one design, its worst disagreement printed under `label`.
void ReportCheck(const char* label, const ParameterSet& ps) {
  std::printf("%s: worst relative disagreement %.2e\n", label, CheckAgainstFiniteDifferences(ps));
}

TEST(VehicleGradientTest, IdealActuatorMatchesFiniteDifferences) {
  ReportCheck("ideal (cv 9000, ca 400)", Design("ideal", 5.0, 9000.0, 400.0));
}

TEST(VehicleGradientTest, Lag1ActuatorMatchesFiniteDifferences) {
  ReportCheck("lag1 3 Hz (cv 9000, ca 400)", Design("lag1", 3.0, 9000.0, 400.0));
}

TEST(VehicleGradientTest, Lag2ActuatorMatchesFiniteDifferences) {
  ReportCheck("lag2 5 Hz (cv 5000, ca 200)", Design("lag2", 5.0, 5000.0, 200.0));
}

TEST(VehicleGradientTest, PrintedEquationFormMatchesFiniteDifferences) {
  // Acceleration feedback without lag (the printed eq 3.4.5): TFm = 1.
  ParameterSet ps = Design("lag1", 5.0, 9000.0, 400.0);
  ps.Set("actuator.lag_acceleration_feedback", false, kHere);
  ReportCheck("lag1 5 Hz printed form", ps);
}

TEST(VehicleGradientTest, SubsetOfKeysInCallerOrder) {
  VehicleModel model;
  const ParameterSet ps = Design("lag1", 3.0, 9000.0, 400.0);
  std::vector<std::vector<double>> both, ca_only;
  ASSERT_TRUE(
      model.MetricGradients(ps, {"control.cv", "control.ca"}, {"rms_front_accel_g"}, &both));
  ASSERT_TRUE(model.MetricGradients(ps, {"control.ca"}, {"rms_front_accel_g"}, &ca_only));
  ASSERT_EQ(ca_only.size(), 1u);
  ASSERT_EQ(ca_only[0].size(), 1u);
  EXPECT_EQ(ca_only[0][0], both[0][1]);
  EXPECT_NE(both[0][0], 0.0);
}

TEST(VehicleGradientTest, UnsupportedCasesReturnFalse) {
  VehicleModel model;
  EXPECT_TRUE(model.HasMetricGradients({"control.cv", "control.ca"}));
  EXPECT_TRUE(model.HasMetricGradients({"control.ca"}));
  EXPECT_FALSE(model.HasMetricGradients({}));
  EXPECT_FALSE(model.HasMetricGradients({"control.cv", "vehicle.ksy"}));
  EXPECT_FALSE(model.HasMetricGradients({"actuator.bandwidth_hz"}));

  std::vector<std::vector<double>> jac;
  const ParameterSet local = Design("ideal", 5.0, 9000.0, 400.0);
  // Unsupported key, unsupported metrics (max, eigenvalue, ride index).
  EXPECT_FALSE(model.MetricGradients(local, {"vehicle.ksy"}, {"rms_front_accel_g"}, &jac));
  for (const char* metric : {"stroke_bumpstop_ratio", "spectral_abscissa_1_s", "critical_speed_mph",
                             "sperling_wz_lateral_front", "no_such_metric"})
    EXPECT_FALSE(model.MetricGradients(local, {"control.cv"}, {metric}, &jac)) << metric;
  // Passive car.
  ParameterSet passive = local;
  passive.Set("control.law", std::string("passive"), kHere);
  EXPECT_FALSE(model.MetricGradients(passive, {"control.cv"}, {"rms_front_accel_g"}, &jac));
  // Unstable design: Evaluate() fails, so does the gradient.
  ParameterSet fast = local;
  fast.Set("operation.speed_mph", 260.0, kHere);
  fast.Set("control.cv", 0.0, kHere);
  fast.Set("control.ca", 0.0, kHere);
  ASSERT_FALSE(model.Evaluate(fast, EvaluationOptions{}).ok());
  EXPECT_FALSE(model.MetricGradients(fast, {"control.cv"}, {"rms_front_accel_g"}, &jac));
}

TEST(VehicleGradientTest, ReportsGradientCost) {
  VehicleModel model;
  const ParameterSet ps = Design("lag1", 3.0, 9000.0, 400.0);
  std::vector<std::vector<double>> jac;
  constexpr int kReps = 10;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  for (int r = 0; r < kReps; ++r)
    ASSERT_TRUE(model.MetricGradients(ps, {"control.cv", "control.ca"}, kMetrics, &jac));
  const auto t1 = Clock::now();
  for (int r = 0; r < kReps; ++r) ASSERT_TRUE(model.Evaluate(ps, EvaluationOptions{}).ok());
  const auto t2 = Clock::now();
  ParameterSet with_vcrit = ps;
  with_vcrit.Set("solver.compute_critical_speed", true, kHere);
  for (int r = 0; r < kReps; ++r) ASSERT_TRUE(model.Evaluate(with_vcrit, EvaluationOptions{}).ok());
  const auto t3 = Clock::now();
  const double tg = std::chrono::duration<double, std::milli>(t1 - t0).count() / kReps;
  const double te = std::chrono::duration<double, std::milli>(t2 - t1).count() / kReps;
  const double tc = std::chrono::duration<double, std::milli>(t3 - t2).count() / kReps;
  // Informational (timings on a shared machine are not a pass/fail criterion).
  std::printf(
      "one gradient (2 keys, %zu metrics): %.2f ms; one evaluation: %.2f ms without, %.2f ms "
      "with the critical speed\n",
      kMetrics.size(), tg, te, tc);
}

}  // namespace
}  // namespace railopt::vehicle
