// A designer's limits on the linearized car (vehicle/design_limits.h): Rice's
// crossing rate against a closed-form PSD, Davenport's peak against the
// exact expectation of the largest of N Gaussian peaks, and the metrics and
// the travel check on the pneumatic car.
#include <railopt/vehicle/design_limits.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <railopt/core/units.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/vehicle_model.h>

#include <gtest/gtest.h>
#include "test_constants.h"

namespace railopt::vehicle {
namespace {

// A stroke PSD flat at s0 (in^2/Hz) from f0 = 1e-3 Hz to fc and nothing
// outside: sigma^2 = s0 (fc - f0), sigma_v^2 = (2 pi)^2 s0 (fc^3 - f0^3) / 3,
// nu_0 = sigma_v / (2 pi sigma). Its rms and the rate's, integrated on a log
// grid by the rule the car's metrics use.
StrokeStatistics BandLimitedStroke(double s0, double fc) {
  std::vector<double> f, stroke, rate;
  const int points = 2001;  // 1e-3 Hz to fc, log-spaced, both ends on the grid
  for (int i = 0; i < points; ++i) {
    const double x = 1e-3 * std::pow(fc / 1e-3, i / (points - 1.0));
    f.push_back(x);
    stroke.push_back(s0);
    rate.push_back(std::pow(units::kTwoPi * x, 2) * s0);
  }
  return {std::sqrt(MeanSquareLogTrapezoid(f, stroke)), std::sqrt(MeanSquareLogTrapezoid(f, rate))};
}

TEST(DesignLimitsTest, RiceRateMatchesTheClosedFormOfABandLimitedPsd) {
  const double s0 = 0.02, fc = 2.0;  // in^2/Hz, Hz: sigma = 0.2 in, nu_0 = 1.15 Hz
  const StrokeStatistics s = BandLimitedStroke(s0, fc);
  // The band from f0 = 1e-3 Hz (the grid's start) to fc, exactly.
  const double f0 = 1e-3;
  const double sigma = std::sqrt(s0 * (fc - f0));
  const double nu0 = std::sqrt((fc * fc * fc - f0 * f0 * f0) / (3.0 * (fc - f0)));
  const double level = 0.5, offset = 0.1;
  const double expected = 60.0 * nu0 *
                          (std::exp(-0.5 * std::pow((level - offset) / sigma, 2)) +
                           std::exp(-0.5 * std::pow((level + offset) / sigma, 2)));
  // 1e-4: the log-trapezoid's error on a ~600-per-decade grid, carried
  // through the exponents (level/sigma)^2 / 2 of about 2 and 4.5 (measured
  // 7e-6); a rate off by the factor 2 of one direction, or a missing offset,
  // is 10 % or more away.
  EXPECT_NEAR(LimitReachRatePerMin(s, level, offset), expected, 1e-4 * expected);
  // Without offset, both directions: twice the up-crossing rate.
  EXPECT_DOUBLE_EQ(LimitReachRatePerMin(s, level, 0.0), 120.0 * RiceUpcrossingRate(s, level));
  EXPECT_EQ(LimitReachRatePerMin(s, std::numeric_limits<double>::infinity(), offset), 0.0);
  EXPECT_EQ(RiceUpcrossingRate(StrokeStatistics{}, level), 0.0);
}

// The exact expectation of the largest of N independent Gaussian peaks of
// either sign as Davenport models them: P(max < x) = exp(-N exp(-x^2 / 2)).
double ExactExpectedLargest(double n) {
  double sum = 0.0;
  const double dx = 1e-4;
  for (double x = 0.5 * dx; x < 12.0; x += dx) sum += (1.0 - std::exp(-n * std::exp(-0.5 * x * x)));
  return sum * dx;
}

TEST(DesignLimitsTest, DavenportPeakIsTheExpectedLargestOfItsPeaks) {
  // nu_0 = 1 Hz: N = 2 nu_0 T = 10^4 peaks over 5000 s.
  const StrokeStatistics s{0.3, units::kTwoPi * 0.3};
  const double peak = DavenportExpectedPeak(s, 5000.0);
  const double exact = 0.3 * ExactExpectedLargest(1e4);
  // 0.5 %: Davenport's asymptotic form is 0.25 % above the exact value at
  // N = 10^4 (scipy quadrature: 4.4264 against 4.4154); without its 0.5772
  // term it would be 2.8 % below.
  EXPECT_NEAR(peak, exact, 5e-3 * exact);
  // The known value at N = 1000: sqrt(2 ln 1000) = 3.7169, + 0.5772 / 3.7169.
  EXPECT_NEAR(GaussianPeakFactor(1.0, 500.0), 3.8722, 1e-4);
}

ParameterSet PneumaticCar(const Model& model, const std::string& kind) {
  ParameterSet ps(&model.schema());
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string("pneumatic"), kHere);
  ps.Set("actuator.kind", kind, kHere);
  ps.Set("actuator.kf", 0.003, kHere);
  ps.Set("actuator.dead_volume", 2.5, kHere);
  ps.Set("valve.max_area", 0.14, kHere);
  ps.Set("solver.compute_critical_speed", false, kHere);
  return ps;
}

Evaluation EvaluateCar(const Model& model, const ParameterSet& ps) {
  model.Validate(ps);
  return model.Evaluate(ps, EvaluationOptions{});
}

TEST(DesignLimitsTest, StrokeAndSupplyMetricsFollowTheCarsStatistics) {
  VehicleModel model;
  ParameterSet ps = PneumaticCar(model, "airspring");
  ps.Set("operation.curving_offset_in", 0.2, kHere);
  const Evaluation ev = EvaluateCar(model, ps);
  ASSERT_TRUE(ev.ok()) << ev.reason;
  const Metrics& m = ev.metrics;
  std::array<StrokeStatistics, 2> s;
  s[0] = {m.Get("rms_front_stroke_in"), 12.0 * m.Get("rms_front_actuator_velocity_ft_s")};
  s[1] = {m.Get("rms_rear_stroke_in"), 12.0 * m.Get("rms_rear_actuator_velocity_ft_s")};
  // The rates are the car's: both trucks, both directions, the offset on.
  const double contacts =
      LimitReachRatePerMin(s[0], 1.5, 0.2) + LimitReachRatePerMin(s[1], 1.5, 0.2);
  EXPECT_NEAR(m.Get("bumpstop_contact_rate_per_min"), contacts, 1e-12 * contacts);
  EXPECT_GT(contacts, 0.0);
  const double peak =
      std::max(DavenportExpectedPeak(s[0], 600.0), DavenportExpectedPeak(s[1], 600.0));
  EXPECT_NEAR(m.Get("peak_stroke_in"), peak + 0.2, 1e-12);
  EXPECT_NEAR(m.Get("peak_stroke_clearance_ratio"), (peak + 0.2) / 1.5, 1e-12);
  // The airspring empties at (V_o + V_d + line volume) / A_vo = 162.5 / 27.3 in:
  // rarely reached.
  EXPECT_LT(m.Get("travel_limit_crossing_rate_per_min"), m.Get("bumpstop_contact_rate_per_min"));
  EXPECT_NEAR(m.Get("free_air_cfm_per_car"), 2.0 * m.Get("free_air_cfm"), 1e-12);
  EXPECT_NEAR(m.Get("free_air_supply_fraction"), m.Get("free_air_cfm_per_car") / 25.0, 1e-12);
  // At most the supply's margin over the mean pressure, less the excursion.
  EXPECT_LT(m.Get("min_chamber_pressure_margin_psi"), 144.7 - m.Get("chamber_mean_pressure_psia"));
}

TEST(DesignLimitsTest, LineVolumeAddsToTheDeadVolume) {
  VehicleModel model;
  ParameterSet lines = PneumaticCar(model, "cylinder");
  lines.Set("actuator.travel_in", 3.0, kHere);
  ParameterSet dead = lines;
  dead.Set("actuator.dead_volume", 12.5, kHere);
  dead.Set("actuator.line_volume_in3", 0.0, kHere);  // 10 in^3 by default
  const Evaluation a = EvaluateCar(model, lines), b = EvaluateCar(model, dead);
  ASSERT_TRUE(a.ok()) << a.reason;
  ASSERT_TRUE(b.ok()) << b.reason;
  for (const char* name :
       {"rms_front_accel_g", "avg_flow_lbm_s", "min_chamber_pressure_margin_psi"})
    EXPECT_DOUBLE_EQ(a.metrics.Get(name), b.metrics.Get(name)) << name;
  ParameterSet none = dead;
  none.Set("actuator.dead_volume", 2.5, kHere);
  const Evaluation c = EvaluateCar(model, none);
  ASSERT_TRUE(c.ok()) << c.reason;
  EXPECT_NE(a.metrics.Get("avg_flow_lbm_s"), c.metrics.Get("avg_flow_lbm_s"));
}

TEST(DesignLimitsTest, ACylinderWithoutTravelBeyondTheStopsIsInfeasible) {
  VehicleModel model;
  ParameterSet ps = PneumaticCar(model, "cylinder");
  ps.Set("actuator.travel_in", 1.5, kHere);  // = the clearance: no room for the stops
  const Evaluation tight = EvaluateCar(model, ps);
  EXPECT_EQ(tight.status, EvaluationStatus::kInfeasibleDesign);
  EXPECT_NE(tight.reason.find("actuator.travel_in"), std::string::npos) << tight.reason;
  EXPECT_NE(tight.reason.find("compression"), std::string::npos) << tight.reason;
  ps.Set("actuator.travel_in", 3.0, kHere);
  const Evaluation roomy = EvaluateCar(model, ps);
  ASSERT_TRUE(roomy.ok()) << roomy.reason;
  // Its travel limit is the end stop at 3 in, inside the chamber's 3 + 12.5 / 25.
  const double rate = roomy.metrics.Get("travel_limit_crossing_rate_per_min");
  EXPECT_GT(rate, 0.0);
  EXPECT_LT(rate, roomy.metrics.Get("bumpstop_contact_rate_per_min"));
  // Without stops there is no compression to leave room for.
  ps.Set("actuator.travel_in", 1.5, kHere);
  ps.Set("bumpstop.stiffness", 0.0, kHere);
  EXPECT_TRUE(EvaluateCar(model, ps).ok());
}

}  // namespace
}  // namespace railopt::vehicle
