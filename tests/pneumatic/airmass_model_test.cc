#include <gtest/gtest.h>

#include <railopt/core/error.h>
#include <railopt/model/model_registry.h>
#include <railopt/pneumatic/pneumatic_models.h>

namespace railopt::pneumatic {
namespace {

TEST(AirmassModelTest, ContractKeysAndMetrics) {
  const auto model = MakeAirmassModel();
  EXPECT_EQ(model->name(), "airmass");
  for (const char* key : {"actuator.mode",
                          "actuator.kf",
                          "valve.kind",
                          "valve.max_area",
                          "input.scale",
                          "failure",
                          "sim.dt",
                          "sim.integrator",
                          "vehicle.mc",
                          "vehicle.ksy",
                          "vehicle.csy",
                          "control.cv",
                          "control.ca",
                          "actuator.kind",
                          "actuator.dead_volume",
                          "actuator.polytropic_n",
                          "valve.switch_time",
                          "valve.dead_zone",
                          "actuator.force_feedback",
                          "sim.duration",
                          "gas.R",
                          "supply.pressure"}) {
    EXPECT_NE(model->schema().Find(key), nullptr) << key;
  }
  EXPECT_EQ(model->schema().Find("vehicle.mc")->unit, "slug");
  EXPECT_EQ(std::get<std::string>(model->schema().Find("sim.integrator")->default_value),
            "adaptive");
  const auto names = model->metric_names();
  for (const char* metric :
       {"rms_displacement_in", "rms_stroke_in", "mean_stroke_in", "rms_force_lb", "rms_aeff_in2",
        "peak_aeff_in2", "avg_flow_lbm_s", "rms_accel_g"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), metric), names.end()) << metric;
  }
}

TEST(AirmassModelTest, EvaluatesWithTraceAndEveryDeclaredMetric) {
  const auto model = MakeAirmassModel();
  ParameterSet p(&model->schema());
  p.Set("sim.integrator", std::string("dysys-rk4"), SourceLocation{"test", 1});
  p.Set("sim.dt", 0.001, SourceLocation{"test", 2});
  model->Validate(p);
  EvaluationOptions eo;
  eo.record_tables = true;
  const Evaluation e = model->Evaluate(p, eo);
  ASSERT_TRUE(e.ok()) << e.reason;
  for (const std::string& name : model->metric_names()) {
    EXPECT_NE(e.metrics.Find(name), nullptr) << name;
  }
  // Reported in the declared order, so no name was copied.
  EXPECT_TRUE(e.metrics.shares_names());
  ASSERT_EQ(e.tables.size(), 1u);
  EXPECT_EQ(e.tables[0].name, "trace");
  EXPECT_EQ(e.tables[0].columns[0], "time_s");
  EXPECT_EQ(e.tables[0].rows(), 6301u);
  // 1200 slug becomes 100 lbf-s^2/in: the passive carbody then has the thesis'
  // acceleration (Table 4.5.4, 0.0478 g); with slugs taken as lbf-s^2/in it would not.
  p.Set("actuator.mode", std::string("passive"), SourceLocation{"test", 3});
  const Evaluation passive = model->Evaluate(p, EvaluationOptions());
  ASSERT_TRUE(passive.ok());
  EXPECT_NEAR(passive.metrics.Get("rms_accel_g"), 0.0478, 0.0478 * 0.01);
}

TEST(AirmassModelTest, BadInputIsAUserErrorNamingTheKey) {
  const auto model = MakeAirmassModel();
  ParameterSet p(&model->schema());
  EXPECT_THROW(p.Set("vehicle.mc", -1.0, SourceLocation{"f.toml", 3}), UserError);
  EXPECT_THROW(p.Set("sim.dt", 0.0, SourceLocation{"f.toml", 4}), UserError);
  p.Set("supply.pressure", 10.0, SourceLocation{"f.toml", 5});
  try {
    model->Validate(p);
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_EQ(error.key(), "supply.pressure");
    EXPECT_EQ(error.where().line, 5);
  }
}

TEST(AirmassModelTest, NonFiniteMetricIsAFailureNamingIt) {
  // A fixed RK4 step far past the passive carbody's stability limit
  // (c_sy dt / M_c ~ 1e7): the states grow to ~1e262 in ten steps, their
  // squares overflow, and the rms is not finite (it read 0 once, an ok result
  // of garbage). The failure says which metric, as a sentence.
  const auto model = MakeAirmassModel();
  ParameterSet p(&model->schema());
  const SourceLocation here{"test", 1};
  p.Set("actuator.mode", std::string("passive"), here);
  p.Set("sim.integrator", std::string("rk4"), here);
  p.Set("vehicle.mc", 0.01, here);
  p.Set("vehicle.csy", 25000.0, here);
  p.Set("sim.dt", 0.4, here);
  p.Set("sim.duration", 4.0, here);
  model->Validate(p);
  const Evaluation e = model->Evaluate(p, EvaluationOptions());
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.reason.find("is not finite"), std::string::npos) << e.reason;
}

TEST(AirmassModelTest, OtherModelsEvaluate) {
  // Each pneumatic model is registered under its name (pneumatic_registration.cc).
  for (const std::string name :
       {"airmass", "valve-step", "stroke-disturbance", "pneumatic-sizing"}) {
    const auto model = MakeModel(name);
    ASSERT_NE(model, nullptr) << name;
    ParameterSet p(&model->schema());
    if (model->schema().Find("sim.integrator") != nullptr) {
      p.Set("sim.integrator", std::string("dysys-rk4"), SourceLocation{});
    }
    if (name == "airmass") p.Set("sim.duration", 0.5, SourceLocation{});
    model->Validate(p);
    const Evaluation e = model->Evaluate(p, EvaluationOptions());
    ASSERT_TRUE(e.ok()) << name << ": " << e.reason;
    for (const std::string& metric : model->metric_names()) {
      EXPECT_NE(e.metrics.Find(metric), nullptr) << name << " " << metric;
    }
    EXPECT_NE(model->Clone(), nullptr);
  }
  EXPECT_EQ(MakeModel("nope"), nullptr);
}

}  // namespace
}  // namespace railopt::pneumatic
