// The time-domain car (vehicle/vehicle_time_model.h) against the
// frequency-domain car on the same inputs, and its own checks: stroke
// statistics, failures, bad input, a diverging integration.
#include <railopt/vehicle/vehicle_time_model.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/vehicle_model.h>

#include <gtest/gtest.h>
#include "model_evaluation.h"
#include "test_constants.h"

namespace railopt::vehicle {
namespace {

// 100 mph on class 6 track; the record's band [1/T, 200 Hz] given to the
// frequency model too (a periodic realization of length T has no content
// below 1/T). 8 realizations of 60 s after a 5 s warm-up.
Assignments LinearCase(const std::string& law, const std::string& dynamics) {
  constexpr double kDuration = 65.0;
  return {{"control.law", law},
          {"actuator.dynamics", dynamics},
          {"actuator.bandwidth_hz", 3.0},
          {"solver.compute_critical_speed", false},
          {"solver.f_min_hz", 1.0 / kDuration},
          {"solver.f_max_hz", 200.0},
          {"sim.duration", kDuration},
          {"sim.warmup", 5.0},
          {"track.realizations", static_cast<std::int64_t>(8)},
          {"track.seed", static_cast<std::int64_t>(11)}};
}

// Ensemble rms against the frequency model: within its 95 % interval (1.96
// standard errors) and within 3 %.
void ExpectAgreement(const Metrics& time, const Metrics& frequency, const std::string& metric) {
  const double t = time.Get(metric), f = frequency.Get(metric);
  const double se = time.Get(metric + ".std_error");
  EXPECT_LE(std::abs(t - f), 1.96 * se) << metric << ": time " << t << ", frequency " << f;
  EXPECT_LE(std::abs(t - f), 0.03 * f) << metric << ": time " << t << ", frequency " << f;
}

class LinearActuators : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(LinearActuators, EnsembleRmsAgreesWithTheFrequencyModel) {
  const auto [law, dynamics] = GetParam();
  const Assignments values = LinearCase(law, dynamics);
  const Metrics time = EvaluateOk(VehicleTimeModel(), values);
  const Metrics frequency = EvaluateOk(VehicleModel(), values);
  for (const char* metric :
       {"rms_front_accel_g", "rms_rear_accel_g", "rms_cg_accel_g", "rms_front_stroke_in",
        "rms_rear_stroke_in", "iso2631_wd_rms_front_m_s2"})
    ExpectAgreement(time, frequency, metric);
  if (std::string(law) == "local") {
    ExpectAgreement(time, frequency, "rms_front_actuator_force_lb");
    ExpectAgreement(time, frequency, "rms_rear_actuator_force_lb");
  }
}

INSTANTIATE_TEST_SUITE_P(PassiveIdealLag1, LinearActuators,
                         ::testing::Values(std::make_pair("passive", "ideal"),
                                           std::make_pair("local", "ideal"),
                                           std::make_pair("local", "lag1")));

// The thesis pneumatic design (0.14 in^2 valves, k_f = 0.003 in^2/lb) at a
// tenth of the class 6 PSD: the valve rarely saturates, and the nonlinear car
// agrees with the equivalent linearization within 5 %.
TEST(VehicleTime, PneumaticAtSmallAmplitudeAgreesWithTheLinearizedCar) {
  Assignments values = LinearCase("local", "pneumatic");
  values.push_back({"track.scale", 0.1});
  values.push_back({"actuator.kf", 0.003});
  values.push_back({"valve.max_area", 0.14});
  values.push_back({"valve.bandwidth_hz", 30.0});
  const Metrics time = EvaluateOk(VehicleTimeModel(), values);
  const Metrics frequency = EvaluateOk(VehicleModel(), values);
  for (const char* metric :
       {"rms_front_accel_g", "rms_rear_accel_g", "rms_front_stroke_in", "rms_rear_stroke_in",
        "rms_front_actuator_force_lb", "iso2631_wd_rms_front_m_s2", "avg_flow_lbm_s"}) {
    const double t = time.Get(metric), f = frequency.Get(metric);
    EXPECT_NEAR(t, f, 0.05 * f) << metric << ": time " << t << ", frequency " << f;
  }
  EXPECT_LT(time.Get("valve_saturation_fraction"), 0.02);
}

// A measured track file (the class 6 PSDs tabulated, 40 points a decade):
// the same seeds draw the same normals, so the realization differs from the
// analytic class's only by the table's log-log interpolation, 0.5 % (the
// frequency model's tolerance for the same file, vehicle_model_test).
TEST(VehicleTime, AMeasuredTrackFileIsSynthesizedLikeTheClassItTabulates) {
  const std::string path = ::testing::TempDir() + "/railopt-time-track.csv";
  {
    const track::AnalyticTrackParameters c6 = track::FraClass(6);
    std::ofstream out(path);
    out.precision(12);
    out << "wavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,crosslevel_in2_per_rad_per_ft\n";
    for (int i = 0; i <= 200; ++i) {
      const double omega_ft = 1e-4 * std::pow(10.0, 5.0 * i / 200.0);
      out << omega_ft << "," << track::AlignmentPsd(c6, omega_ft / 12.0) / 12.0 << ","
          << track::CrosslevelPsd(c6, omega_ft / 12.0) / 12.0 << "\n";
    }
  }
  Assignments values = LinearCase("local", "ideal");
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  values.push_back({"sim.duration", 25.0});
  const Metrics fra = EvaluateOk(VehicleTimeModel(), values);
  values.push_back({"track.kind", std::string("measured")});
  values.push_back({"track.file", path});
  const Metrics measured = EvaluateOk(VehicleTimeModel(), values);
  for (const char* m : {"rms_front_accel_g", "rms_rear_stroke_in", "rms_cg_accel_g"})
    EXPECT_NEAR(measured.Get(m) / fra.Get(m), 1.0, 5e-3) << m;
  std::remove(path.c_str());
}

// Without bump stops the stroke of a long run is Gaussian: its largest |y|
// lies near Davenport's expectation sigma (sqrt(2 ln N) + 0.5772 / sqrt(2 ln N))
// with N = 2 nu_0 T peaks of either sign, nu_0 = sigma_v / (2 pi sigma) the
// zero-upcrossing rate (sigma_v the stroke rate's rms, from the frequency model).
TEST(VehicleTime, PeakStrokeOfALongRunIsNearTheGaussianExpectation) {
  Assignments values = LinearCase("local", "ideal");
  values.push_back({"sim.duration", 305.0});
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});  // 600 s kept
  values.push_back({"bumpstop.stiffness", 0.0});
  values.push_back({"solver.f_min_hz", 1.0 / 305.0});
  const Metrics time = EvaluateOk(VehicleTimeModel(), values);
  const Metrics frequency = EvaluateOk(VehicleModel(), values);
  const double sigma = time.Get("rms_front_stroke_in");
  const double sigma_v = frequency.Get("rms_front_actuator_velocity_ft_s") * 12.0;
  const double peaks = 2.0 * sigma_v / (2.0 * 3.141592653589793 * sigma) * 600.0;
  const double root = std::sqrt(2.0 * std::log(peaks));
  const double expected = sigma * (root + 0.5772 / root);
  EXPECT_NEAR(time.Get("peak_front_stroke_in"), expected, 0.2 * expected);
  EXPECT_EQ(time.Get("bumpstop_contacts"), 0.0);
}

// Stops of 1 lb/ft at 1 in: contacts are counted (a few a second) but move
// nothing, so the stroke stays the linear car's Gaussian process and three
// estimates of one rate must agree: the frequency model's Rice rate, Rice on
// the ensemble's own stroke moments, and the count.
TEST(VehicleTime, TheContactRateOfTheMomentsAgreesWithTheCountAndTheLinearCar) {
  Assignments values = LinearCase("local", "ideal");
  values.push_back({"bumpstop.clearance", 1.0});
  values.push_back({"bumpstop.stiffness", 1.0});
  const Metrics time = EvaluateOk(VehicleTimeModel(), values);
  const Metrics frequency = EvaluateOk(VehicleModel(), values);
  const double moments = time.Get("bumpstop_contact_rate_per_min");
  const double se = time.Get("bumpstop_contact_rate_per_min.std_error");
  const double counted = time.Get("bumpstop_contacts_per_min");
  const double linear = frequency.Get("bumpstop_contact_rate_per_min");
  const double minutes = 8 * 60.0 / 60.0;
  EXPECT_GT(se, 0.0);
  EXPECT_LT(se, 0.1 * moments) << "the moments pin the rate down";
  // The moments' estimate against the linear car: its sampling error (3 se).
  EXPECT_NEAR(moments, linear, 3.0 * se) << "linear " << linear;
  // The count against the moments: a Poisson count's 3 sigma plus 3 se.
  const double count_sigma = std::sqrt(counted * minutes) / minutes;
  EXPECT_NEAR(counted, moments, 3.0 * (count_sigma + se)) << "counted " << counted;
  EXPECT_NEAR(time.Get("rms_front_stroke_rate_in_s"),
              12.0 * frequency.Get("rms_front_actuator_velocity_ft_s"),
              3.0 * time.Get("rms_front_stroke_rate_in_s.std_error"));
}

// One realization runs; its metrics have no standard errors (absent, not 0).
TEST(VehicleTime, OneRealizationHasNoStandardErrors) {
  Assignments values = LinearCase("local", "ideal");
  values.push_back({"track.realizations", static_cast<std::int64_t>(1)});
  const Metrics time = EvaluateOk(VehicleTimeModel(), values);
  EXPECT_GT(time.Get("rms_front_accel_g"), 0.0);
  EXPECT_GT(time.Get("bumpstop_contact_rate_per_min"), -1.0);
  for (const auto& [name, value] : time.items()) {
    if (name.find(".std_error") != std::string::npos) {
      EXPECT_TRUE(Metrics::IsAbsent(value)) << name << " = " << value;
    }
  }
}

TEST(VehicleTime, BumpStopsLimitTheStrokeAndAreCounted) {
  Assignments values = LinearCase("local", "ideal");
  values.push_back({"track.scale", 4.0});  // twice the class 6 roughness amplitude
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  Assignments free = values;
  free.push_back({"bumpstop.stiffness", 0.0});
  const Metrics stopped = EvaluateOk(VehicleTimeModel(), values);
  const Metrics unstopped = EvaluateOk(VehicleTimeModel(), free);
  EXPECT_GT(stopped.Get("bumpstop_contacts"), 0.0);
  EXPECT_LT(stopped.Get("peak_front_stroke_in"), unstopped.Get("peak_front_stroke_in"));
}

// A failed rear actuator (valves closed: a sealed airspring pair) leaves the
// front one working: the rear valve area is zero, the front one is not.
TEST(VehicleTime, AFailureActsOnTheTrucksNamed) {
  Assignments values = LinearCase("local", "pneumatic");
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  values.push_back({"sim.duration", 20.0});
  values.push_back({"failure", std::string("closed")});
  values.push_back({"failure.truck", std::string("rear")});
  const Metrics m = EvaluateOk(VehicleTimeModel(), values);
  EXPECT_EQ(m.Get("rms_rear_valve_area_in2"), 0.0);
  EXPECT_GT(m.Get("rms_front_valve_area_in2"), 0.01);
}

TEST(VehicleTime, BangBangValvesRun) {
  Assignments values = LinearCase("local", "pneumatic");
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  values.push_back({"sim.duration", 20.0});
  values.push_back({"valve.kind", std::string("bang-bang")});
  values.push_back({"valve.switch_time", 0.01});
  values.push_back({"valve.dead_zone", 50.0});
  const Metrics m = EvaluateOk(VehicleTimeModel(), values);
  EXPECT_GT(m.Get("avg_flow_lbm_s"), 0.0);
  EXPECT_TRUE(Metrics::IsAbsent(m.Get("valve_saturation_fraction")));  // a spool's figure only
}

// Pressure feedback (section 5.4: (P_a - P_b) A_po instead of a load cell)
// runs through the same force loop; its force error differs from the load
// cell's by the area terms, so the ride differs a little.
TEST(VehicleTime, PressureFeedbackRuns) {
  Assignments values = LinearCase("local", "pneumatic");
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  values.push_back({"sim.duration", 20.0});
  const Metrics load_cell = EvaluateOk(VehicleTimeModel(), values);
  values.push_back({"actuator.force_feedback", std::string("pressure")});
  const Metrics pressure = EvaluateOk(VehicleTimeModel(), values);
  const double a = load_cell.Get("rms_front_accel_g"), b = pressure.Get("rms_front_accel_g");
  EXPECT_NE(a, b);
  EXPECT_NEAR(b, a, 0.2 * a);
}

// The classic RK4 on the car at 20 mph with a 2 ms step: |lambda h| = 3.5 for
// the fastest creep mode, beyond RK4's 2.785. The run diverges, and that is a
// failed case with its reason, not a crash; the exponential RK4 runs.
TEST(VehicleTime, ADivergingIntegrationIsAFailedCase) {
  const VehicleTimeModel model;
  Assignments values = LinearCase("passive", "ideal");
  values.push_back({"operation.speed_mph", 20.0});
  values.push_back({"sim.dt", 0.002});
  values.push_back({"sim.duration", 20.0});
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  values.push_back({"sim.integrator", std::string("rk4")});
  const Evaluation failed = model.Evaluate(ParametersOf(model, values), {});
  EXPECT_FALSE(failed.ok());
  EXPECT_NE(failed.reason.find("diverging integration"), std::string::npos) << failed.reason;
  values.back() = {"sim.integrator", std::string("exponential-rk4")};
  EXPECT_TRUE(model.Evaluate(ParametersOf(model, values), {}).ok());
}

// A cylinder whose travel is far below the strokes of class 6 track reaches
// its end stop (0.3 in), long before a chamber of 30 in^3 dead volume would
// empty (0.3 + 30 / 25 in): an infeasible design, with that reason.
TEST(VehicleTime, ACylinderThatReachesItsEndStopIsInfeasible) {
  const VehicleTimeModel model;
  Assignments values = LinearCase("local", "pneumatic");
  values.push_back({"actuator.kind", std::string("cylinder")});
  values.push_back({"actuator.cylinder_area", 25.0});
  values.push_back({"actuator.dead_volume", 20.0});
  values.push_back({"actuator.travel_in", 0.3});
  values.push_back({"actuator.kf", 0.003});
  values.push_back({"valve.max_area", 0.14});
  values.push_back({"sim.duration", 10.0});
  values.push_back({"track.realizations", static_cast<std::int64_t>(2)});
  const Evaluation failed = model.Evaluate(ParametersOf(model, values), {});
  EXPECT_EQ(failed.status, EvaluationStatus::kInfeasibleDesign) << failed.reason;
  EXPECT_NE(failed.reason.find("end stop at 0.300000 in"), std::string::npos) << failed.reason;
}

// Bad input names the key.
std::string RejectedKey(const Assignments& values) {
  const VehicleTimeModel model;
  try {
    const ParameterSet ps = ParametersOf(model, values);
    model.Validate(ps);
  } catch (const UserError& e) {
    return e.key();
  }
  return "";
}

TEST(VehicleTime, BadInputNamesTheKey) {
  EXPECT_EQ(RejectedKey({{"sim.dt", 0.0}}), "sim.dt");
  EXPECT_EQ(RejectedKey({{"sim.dt", -0.001}}), "sim.dt");
  EXPECT_EQ(RejectedKey({{"sim.duration", 4.0}}), "sim.duration");  // below the 5 s warm-up
  EXPECT_EQ(RejectedKey({{"sim.warmup", 60.0}}), "sim.warmup");     // the whole 60 s run
  EXPECT_EQ(RejectedKey({{"sim.warmup", 70.0}, {"sim.duration", 60.0}}), "sim.warmup");
  EXPECT_EQ(RejectedKey({{"actuator.dynamics", std::string("measured")},
                         {"actuator.file", std::string("x.csv")}}),
            "actuator.file");  // the file is read (and missing) first
  EXPECT_EQ(RejectedKey(
                {{"actuator.dynamics", std::string("pneumatic")}, {"valve.bandwidth_hz", 1000.0}}),
            "valve.bandwidth_hz");
  EXPECT_EQ(RejectedKey({{"track.realizations", static_cast<std::int64_t>(0)}}),
            "track.realizations");  // one is allowed: no standard errors
  EXPECT_EQ(RejectedKey({}), "");
}

}  // namespace
}  // namespace railopt::vehicle
