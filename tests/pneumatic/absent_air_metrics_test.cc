// A pneumatic model's metric that its configuration does not compute is
// absent (NaN, Metrics::AddAbsent), not 0: the air of a passive or ideal
// actuator, the equivalent damping of no stroke. Each against the model's
// ComputesMetric(), and the configuration that computes it gives a number.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <railopt/pneumatic/pneumatic_models.h>

#include <gtest/gtest.h>

namespace railopt::pneumatic {
namespace {

const SourceLocation kTestFile{"absent_air_metrics_test", 1};

// Every declared metric absent exactly where ComputesMetric() says so, else a
// finite number; the absent ones.
std::vector<std::string> AbsentOf(const Model& model, const ParameterSet& p) {
  model.Validate(p);
  const Evaluation e = model.Evaluate(p, {});
  EXPECT_TRUE(e.ok()) << e.reason;
  std::vector<std::string> absent;
  for (const std::string& name : model.metric_names()) {
    const double value = e.metrics.Get(name);
    MetricRequirement needed;
    if (model.ComputesMetric(p, name, &needed)) {
      EXPECT_TRUE(std::isfinite(value)) << name << " = " << value;
    } else {
      EXPECT_TRUE(Metrics::IsAbsent(value)) << name << " = " << value;
      EXPECT_FALSE(needed.setting.empty()) << name;
      absent.push_back(name);
    }
  }
  EXPECT_TRUE(e.metrics.AllFinite(nullptr));
  return absent;
}

ParameterSet AirmassIn(const Model& model, const std::string& mode) {
  ParameterSet p(&model.schema());
  p.Set("actuator.mode", mode, kTestFile);
  p.Set("sim.integrator", std::string("dysys-rk4"), kTestFile);
  p.Set("sim.dt", 0.001, kTestFile);
  p.Set("sim.duration", 2.0, kTestFile);
  return p;
}

TEST(AbsentAirMetrics, PassiveAndIdealActuatorsHaveNoAirAndThePneumaticOnesHave) {
  const auto model = MakeAirmassModel();
  for (const char* mode : {"passive", "ideal"}) {
    const std::vector<std::string> absent = AbsentOf(*model, AirmassIn(*model, mode));
    EXPECT_EQ(absent.size(), 12u) << mode;  // valve area 2, flow 4, pressures 2, power 4
    for (const char* air : {"rms_aeff_in2", "avg_flow_lbm_s", "avg_flow_cfm_per_car",
                            "mean_pressure_b_psia", "power_adiabatic_hp_per_car"})
      EXPECT_NE(std::find(absent.begin(), absent.end(), air), absent.end()) << mode << " " << air;
    for (const char* motion : {"rms_accel_g", "rms_stroke_in", "rms_force_lb"})
      EXPECT_EQ(std::find(absent.begin(), absent.end(), motion), absent.end()) << motion;
  }
  for (const char* mode : {"pneumatic", "pneumatic-linear"})
    EXPECT_TRUE(AbsentOf(*model, AirmassIn(*model, mode)).empty()) << mode;
  MetricRequirement needed;
  EXPECT_FALSE(model->ComputesMetric(AirmassIn(*model, "ideal"), "avg_flow_lbm_s", &needed));
  EXPECT_EQ(needed.key, "actuator.mode");
}

TEST(AbsentAirMetrics, NoStrokeHasNoEquivalentDamping) {
  const auto model = MakeStrokeDisturbanceModel();
  ParameterSet p(&model->schema());
  p.Set("sim.duration", 0.5, kTestFile);
  EXPECT_TRUE(AbsentOf(*model, p).empty());
  p.Set("stroke.amplitude", 0.0, kTestFile);
  EXPECT_EQ(AbsentOf(*model, p), std::vector<std::string>{"equivalent_damping_lb_s_ft"});
}

}  // namespace
}  // namespace railopt::pneumatic
