// A metric a configuration of the car does not compute is absent (NaN in its
// slot, Metrics::AddAbsent), not 0, and the configuration that computes it
// gives a number: each model's ComputesMetric() against what its evaluation
// reports, metric by metric (vehicle/metric_requirements.cc).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <railopt/vehicle/modes_model.h>
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>

#include <gtest/gtest.h>
#include "model_evaluation.h"

namespace railopt::vehicle {
namespace {

// Every declared metric: absent exactly where ComputesMetric() says it is not
// computed, a finite number everywhere else. Returns the absent ones.
std::vector<std::string> ExpectAbsentWhereNotComputed(const Model& model,
                                                      const Assignments& values) {
  const ParameterSet ps = ParametersOf(model, values);
  model.Validate(ps);
  const Evaluation ev = model.Evaluate(ps, {});
  EXPECT_TRUE(ev.ok()) << ev.reason;
  std::vector<std::string> absent;
  for (const std::string& name : model.metric_names()) {
    const double* value = ev.metrics.Find(name);
    EXPECT_NE(value, nullptr) << name << " is not reported";
    if (value == nullptr) continue;
    MetricRequirement needed;
    const bool computed = model.ComputesMetric(ps, name, &needed);
    if (computed) {
      EXPECT_TRUE(std::isfinite(*value)) << name << " = " << *value;
    } else {
      EXPECT_TRUE(Metrics::IsAbsent(*value)) << name << " = " << *value << ", not absent";
      EXPECT_FALSE(needed.key.empty()) << name;
      EXPECT_NE(needed.setting.find(needed.key), std::string::npos) << needed.setting;
      absent.push_back(name);
    }
  }
  std::string bad;
  EXPECT_TRUE(ev.metrics.AllFinite(&bad)) << bad;  // absent is no failure
  return absent;
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

Assignments Car(const std::string& dynamics, bool critical_speed) {
  return {{"control.law", std::string("local")},
          {"actuator.dynamics", dynamics},
          {"actuator.bandwidth_hz", 3.0},
          {"solver.compute_critical_speed", critical_speed}};
}

TEST(AbsentMetrics, TheCriticalSpeedIsAbsentWithoutItsSearchAndANumberWithIt) {
  const VehicleModel model;
  const auto off = ExpectAbsentWhereNotComputed(model, Car("lag1", false));
  EXPECT_TRUE(Contains(off, "critical_speed_mph"));
  const auto on = ExpectAbsentWhereNotComputed(model, Car("lag1", true));
  EXPECT_FALSE(Contains(on, "critical_speed_mph"));
  MetricRequirement needed;
  EXPECT_FALSE(
      model.ComputesMetric(ParametersOf(model, Car("lag1", false)), "critical_speed_mph", &needed));
  EXPECT_EQ(needed.key, "solver.compute_critical_speed");
  EXPECT_EQ(needed.setting, "solver.compute_critical_speed = true");
}

TEST(AbsentMetrics, AnIdealActuatorHasNoBandwidthValveAirOrChambers) {
  const VehicleModel model;
  const auto absent = ExpectAbsentWhereNotComputed(model, Car("ideal", false));
  for (const char* metric :
       {"actuator_bandwidth_hz", "avg_flow_lbm_s", "compressor_power_hp", "free_air_cfm",
        "valve_saturation_fraction", "linearization_validity", "min_chamber_pressure_margin_psi",
        "travel_limit_crossing_rate_per_min", "free_air_supply_fraction"})
    EXPECT_TRUE(Contains(absent, metric)) << metric;
  // What every actuator has stays a number.
  for (const char* metric :
       {"rms_front_accel_g", "avg_power_kw", "bumpstop_contact_rate_per_min", "peak_stroke_in"})
    EXPECT_FALSE(Contains(absent, metric)) << metric;
}

TEST(AbsentMetrics, ALagHasItsBandwidthButNoAir) {
  const auto absent = ExpectAbsentWhereNotComputed(VehicleModel(), Car("lag2", false));
  EXPECT_FALSE(Contains(absent, "actuator_bandwidth_hz"));
  EXPECT_TRUE(Contains(absent, "compressor_power_hp"));
  EXPECT_TRUE(Contains(absent, "avg_flow_lbm_s"));
}

TEST(AbsentMetrics, APneumaticActuatorComputesEveryActuatorFigure) {
  Assignments car = Car("pneumatic", true);
  car.push_back({"actuator.kf", 0.003});
  car.push_back({"valve.max_area", 0.14});
  const auto absent = ExpectAbsentWhereNotComputed(VehicleModel(), car);
  EXPECT_TRUE(absent.empty()) << absent.front();
}

TEST(AbsentMetrics, TheModesModelsCriticalSpeedAndModesBeyondTheCarsAreAbsent) {
  const ModesModel model;
  for (bool critical_speed : {false, true}) {
    const Assignments values = {{"solver.compute_critical_speed", critical_speed}};
    const ParameterSet ps = ParametersOf(model, values);
    const Evaluation ev = model.Evaluate(ps, {});
    ASSERT_TRUE(ev.ok()) << ev.reason;
    EXPECT_EQ(Metrics::IsAbsent(ev.metrics.Get("critical_speed_mph")), !critical_speed);
    EXPECT_EQ(model.ComputesMetric(ps, "critical_speed_mph", nullptr), critical_speed);
    const int modes = static_cast<int>(ev.metrics.Get("num_modes"));
    ASSERT_GT(modes, 0);
    ASSERT_LT(modes, ModesModel::kMaxModes);  // else no slot to leave absent
    for (int i = 1; i <= ModesModel::kMaxModes; ++i) {
      for (const char* figure : {"_frequency_hz", "_damping_ratio", "_dominant_dof"}) {
        const std::string name = "mode_" + std::to_string(i) + figure;
        const double value = ev.metrics.Get(name);
        EXPECT_EQ(Metrics::IsAbsent(value), i > modes) << name << " = " << value;
        if (i <= modes) {
          EXPECT_TRUE(std::isfinite(value)) << name;
        }
      }
    }
    std::string bad;
    EXPECT_TRUE(ev.metrics.AllFinite(&bad)) << bad;
  }
}

// A short record: 2 or 1 realizations of 6 s after a 1 s warm-up.
Assignments TimeCar(const std::string& dynamics, std::int64_t realizations) {
  Assignments values = Car(dynamics, false);
  values.push_back({"sim.duration", 6.0});
  values.push_back({"sim.warmup", 1.0});
  values.push_back({"track.realizations", realizations});
  values.push_back({"actuator.kf", 0.003});
  values.push_back({"valve.max_area", 0.14});
  return values;
}

TEST(AbsentMetrics, TheTimeDomainCarsValveAndAirFiguresNeedAPneumaticActuator) {
  const VehicleTimeModel model;
  const auto ideal = ExpectAbsentWhereNotComputed(model, TimeCar("ideal", 2));
  for (const char* metric :
       {"avg_flow_lbm_s", "avg_flow_lbm_s.std_error", "compressor_power_hp",
        "power_isothermal_hp_per_car", "peak_flow_lbm_s", "valve_saturation_fraction",
        "rms_front_valve_area_in2", "rms_rear_valve_area_in2.std_error"})
    EXPECT_TRUE(Contains(ideal, metric)) << metric;
  EXPECT_FALSE(Contains(ideal, "rms_front_accel_g.std_error"));
  const auto pneumatic = ExpectAbsentWhereNotComputed(model, TimeCar("pneumatic", 2));
  EXPECT_TRUE(pneumatic.empty()) << pneumatic.front();
}

TEST(AbsentMetrics, OneRealizationHasNoStandardErrorsAndABangBangValveNoSaturation) {
  const VehicleTimeModel model;
  const auto one = ExpectAbsentWhereNotComputed(model, TimeCar("pneumatic", 1));
  for (const char* metric : {"rms_front_accel_g.std_error", "avg_flow_lbm_s.std_error",
                             "bumpstop_contact_rate_per_min.std_error"})
    EXPECT_TRUE(Contains(one, metric)) << metric;
  EXPECT_FALSE(Contains(one, "avg_flow_lbm_s"));
  Assignments bang_bang = TimeCar("pneumatic", 2);
  bang_bang.push_back({"valve.kind", std::string("bang-bang")});
  bang_bang.push_back({"valve.bandwidth_hz", 0.0});
  const auto absent = ExpectAbsentWhereNotComputed(model, bang_bang);
  EXPECT_EQ(absent, std::vector<std::string>{"valve_saturation_fraction"});
}

}  // namespace
}  // namespace railopt::vehicle
