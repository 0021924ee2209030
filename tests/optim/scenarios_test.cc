// Problems over operating scenarios: the metric names, the aggregation, and
// the problem that farms (design, scenario) pairs out, against the plain
// model problem evaluated in each scenario by hand.
#include <railopt/optim/scenario_problem.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <railopt/analytic/oscillator_model.h>
#include <railopt/optim/model_problem.h>
#include <railopt/optim/optimizer.h>

namespace railopt::optim {
namespace {

std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const UserError& error) {
    return error.what();
  }
  return "";
}

// The oscillator with a light and a heavy mass (weights 1 and 3).
std::vector<Scenario> Masses() {
  return {{"light", 1.0, {{"oscillator.mass", 600.0}}, {"s.toml", 3}},
          {"heavy", 3.0, {{"oscillator.mass", 2400.0}}, {"s.toml", 7}}};
}

DesignSpace Damping() {
  return DesignSpace({Variable{"oscillator.damping", 50.0, 400.0, Variable::Scale::kLinear, {}}});
}

std::unique_ptr<ScenarioProblem> MassProblem(Goals goals, int threads,
                                             std::vector<Scenario> scenarios = Masses()) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  const std::vector<std::string> metrics = model->metric_names();
  auto pairs = ModelProblem::ScenarioPairs(std::move(model), base, Damping(), scenarios);
  return std::make_unique<ScenarioProblem>(
      std::move(pairs), ScenarioAggregation(metrics, scenarios), std::move(goals), threads);
}

// The model's metrics for damping coordinate u in one scenario, computed as a
// plain study with the scenario's value in its base would.
Metrics PlainMetrics(double u, double mass) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  base.Set("oscillator.mass", mass, {});
  const auto plain = ModelProblem::MetricsOnly(std::move(model), base, Damping());
  const FitnessResult f = plain->Fitness({u});
  EXPECT_TRUE(f.ok()) << f.reason;
  return f.metrics;
}

TEST(ScenarioMetrics, NamesParseAndPrintBothWays) {
  for (const std::string name :
       {"max(rms_accel_g)", "min(rms_accel_g)", "mean(rms_accel_g)", "rms_accel_g@worn-120"}) {
    const auto parsed = ParseScenarioMetric(name);
    ASSERT_TRUE(parsed) << name;
    EXPECT_EQ(parsed->metric, "rms_accel_g");
    EXPECT_EQ(ScenarioMetricName(*parsed), name);
  }
  EXPECT_EQ(ParseScenarioMetric("rms_accel_g@worn")->scenario, "worn");
  EXPECT_EQ(ParseScenarioMetric("max(x)")->kind, ScenarioMetric::Kind::kMax);
  for (const std::string plain : {"rms_accel_g", "max()", "maxi(x)", "@worn", "x@", "max(x"}) {
    EXPECT_FALSE(ParseScenarioMetric(plain)) << plain;
  }
}

TEST(ScenarioMetrics, BadScenariosAreRefusedByName) {
  auto with = [](std::vector<Scenario> s) { return ErrorOf([&] { CheckScenarios(s); }); };
  EXPECT_NE(with({{"a b", 1.0, {}, {"f.toml", 4}}}).find("scenario name 'a b'"), std::string::npos);
  EXPECT_NE(with({{"max(x)", 1.0, {}, {}}}).find("letters, digits"), std::string::npos);
  const std::string twice = with({{"new", 1.0, {}, {}}, {"new", 1.0, {}, {"f.toml", 9}}});
  EXPECT_NE(twice.find("duplicate scenario name 'new'"), std::string::npos) << twice;
  EXPECT_NE(twice.find("f.toml:9"), std::string::npos) << twice;
  EXPECT_NE(with({{"a", -1.0, {}, {}}}).find("weight"), std::string::npos);
  EXPECT_NE(with({{"a", 0.0, {}, {}}, {"b", 0.0, {}, {}}}).find("all 0"), std::string::npos);
  EXPECT_EQ(with({{"a", 0.0, {}, {}}, {"b", 2.0, {}, {}}}), "");
}

TEST(ScenarioMetrics, AggregatesAreTheMaxMinAndWeightedMean) {
  const ScenarioAggregation aggregation({"x_in", "y_g"}, Masses());
  EXPECT_EQ(
      aggregation.names(),
      (std::vector<std::string>{"x_in@light", "x_in@heavy", "max(x_in)", "min(x_in)", "mean(x_in)",
                                "y_g@light", "y_g@heavy", "max(y_g)", "min(y_g)", "mean(y_g)"}));
  std::vector<FitnessResult> per(2);
  per[0].metrics.Add("x_in", 2.0);
  per[0].metrics.Add("y_g", -1.0);
  per[1].metrics.Add("y_g", 5.0);  // another order: read by name
  per[1].metrics.Add("x_in", 6.0);
  const FitnessResult design = aggregation.Aggregate(per);
  ASSERT_TRUE(design.ok());
  EXPECT_EQ(design.metrics.Get("x_in@light"), 2.0);
  EXPECT_EQ(design.metrics.Get("x_in@heavy"), 6.0);
  EXPECT_EQ(design.metrics.Get("max(x_in)"), 6.0);
  EXPECT_EQ(design.metrics.Get("min(x_in)"), 2.0);
  EXPECT_EQ(design.metrics.Get("mean(x_in)"), (1.0 * 2.0 + 3.0 * 6.0) / 4.0);
  EXPECT_EQ(design.metrics.Get("mean(y_g)"), (1.0 * -1.0 + 3.0 * 5.0) / 4.0);
  EXPECT_EQ(design.metrics.Get("min(y_g)"), -1.0);
  EXPECT_EQ(design.wall_time_s, -1.0);  // nothing measured
}

TEST(ScenarioMetrics, AFailedScenarioFailsTheDesignByItsName) {
  const ScenarioAggregation aggregation({"x_in"}, Masses());
  std::vector<FitnessResult> per(2);
  per[0].metrics.Add("x_in", 1.0);
  per[1] = FitnessResult::Failed(EvaluationStatus::kUnstable, "unstable at 120 mph");
  const FitnessResult failed = aggregation.Aggregate(per);
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.status, EvaluationStatus::kUnstable);
  EXPECT_EQ(failed.reason, "scenario 'heavy': unstable at 120 mph");
  per[0] = FitnessResult::NotEvaluated();
  EXPECT_FALSE(aggregation.Aggregate(per).evaluated());
}

TEST(ScenarioMetrics, GoalsNamingAbsentMetricsAreRefusedByName) {
  const ScenarioAggregation aggregation({"rms_g"}, Masses());
  auto require = [&](const std::string& m) {
    return ErrorOf([&] { aggregation.RequireMetric(m, {"st.toml", 12}); });
  };
  EXPECT_EQ(require("max(rms_g)"), "");
  EXPECT_EQ(require("rms_g@heavy"), "");
  const std::string absent = require("max(rms_gg)");
  EXPECT_NE(absent.find("st.toml:12"), std::string::npos) << absent;
  EXPECT_NE(absent.find("'max(rms_gg)': the model has no metric 'rms_gg'"), std::string::npos)
      << absent;
  EXPECT_NE(require("rms_g@worn").find("no scenario 'worn' (scenarios: light, heavy)"),
            std::string::npos);
  EXPECT_NE(require("rms_g").find("differs between the [[scenarios]]"), std::string::npos);
  EXPECT_NE(require("rms").find("no metric 'rms'"), std::string::npos);
}

// Each design's NAME@SCENARIO is exactly the plain model problem's metric with
// the scenario's value in its base, and the objective scores the aggregate.
TEST(ScenarioProblem, EveryScenarioIsThePlainEvaluationInItsParameters) {
  const auto problem =
      MassProblem({{{"max(rms_velocity_in_s)", 2.0, 0.5, {}}},
                   {{"min(damping_ratio)", MetricConstraint::Sense::kMin, 0.1, {}}},
                   {}},
                  2);
  ASSERT_EQ(problem->dimension(), 1u);
  EXPECT_EQ(problem->upper_bounds(), std::vector<double>{1.0});
  for (double u : {0.0, 0.3, 1.0}) {
    const FitnessResult f = problem->Fitness({u});
    ASSERT_TRUE(f.ok()) << f.reason;
    const Metrics light = PlainMetrics(u, 600.0), heavy = PlainMetrics(u, 2400.0);
    for (size_t m = 0; m < light.size(); ++m) {
      const std::string& name = light.name(m);
      EXPECT_EQ(f.metrics.Get(name + "@light"), light.value(m)) << name;
      EXPECT_EQ(f.metrics.Get(name + "@heavy"), heavy.Get(name)) << name;
      EXPECT_EQ(f.metrics.Get("max(" + name + ")"), std::max(light.value(m), heavy.Get(name)));
      EXPECT_DOUBLE_EQ(f.metrics.Get("mean(" + name + ")"),
                       (light.value(m) + 3.0 * heavy.Get(name)) / 4.0);
    }
    EXPECT_EQ(f.objective, 2.0 * f.metrics.Get("max(rms_velocity_in_s)") / 0.5);
    ASSERT_EQ(f.constraints.size(), 1u);
    EXPECT_EQ(f.constraints[0], (0.1 - f.metrics.Get("min(damping_ratio)")) / 0.1);
  }
}

// A batch of designs is one batch of pairs: the same results as one design
// at a time, on any number of threads.
TEST(ScenarioProblem, BatchesAndThreadsDoNotChangeTheResults) {
  const Goals goals{{{"mean(rms_displacement_in)", 1.0, 1.0, {}}}, {}, {}};
  const auto one = MassProblem(goals, 1), two = MassProblem(goals, 2);
  const std::vector<std::vector<double>> points = {{0.1}, {0.5}, {0.9}, {0.2}, {0.7}};
  const auto batch = two->BatchFitness(points, [] { return false; });
  ASSERT_EQ(batch.size(), points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const FitnessResult alone = one->Fitness(points[i]);
    EXPECT_EQ(batch[i].objective, alone.objective);
    EXPECT_EQ(batch[i].metrics.values(), alone.metrics.values());
  }
}

TEST(ScenarioProblem, AStoppedBatchLeavesItsDesignsNotEvaluated) {
  const auto problem = MassProblem({}, 2);
  const auto results = problem->BatchFitness({{0.1}, {0.2}}, [] { return true; });
  for (const auto& r : results) EXPECT_FALSE(r.evaluated());
}

// A scenario the model fails in (c <= 0: unstable) fails every design,
// naming it; a value the schema refuses is an error before any evaluation.
TEST(ScenarioProblem, AFailingScenarioFailsTheDesignByItsName) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  const std::vector<Scenario> scenarios = {{"damped", 1.0, {{"oscillator.damping", 200.0}}, {}},
                                           {"undamped", 1.0, {{"oscillator.damping", -5.0}}, {}}};
  const DesignSpace stiffness(
      {Variable{"oscillator.stiffness", 1000.0, 4000.0, Variable::Scale::kLinear, {}}});
  ScenarioProblem problem(ModelProblem::ScenarioPairs(model->Clone(), base, stiffness, scenarios),
                          ScenarioAggregation(model->metric_names(), scenarios), {}, 2);
  const FitnessResult f = problem.Fitness({0.5});
  EXPECT_FALSE(f.ok());
  EXPECT_EQ(f.reason.rfind("scenario 'undamped': ", 0), 0u) << f.reason;
  const std::vector<Scenario> refused = {
      {"soft", 1.0, {{"oscillator.stiffness", 0.0}}, {"s.toml", 9}}};
  const std::string error =
      ErrorOf([&] { ModelProblem::ScenarioPairs(model->Clone(), base, Damping(), refused); });
  EXPECT_NE(error.find("s.toml:9"), std::string::npos) << error;
  EXPECT_NE(error.find("oscillator.stiffness"), std::string::npos) << error;
}

// The pair problem rebuilt from its definition (what a cluster's worker
// does) evaluates every pair to the same bits.
TEST(ScenarioProblem, ThePairProblemsDefinitionRebuildsIt) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  const auto pairs = ModelProblem::ScenarioPairs(model->Clone(), base, Damping(), Masses());
  const auto rebuilt = ModelProblem::FromDefinition(model->Clone(), pairs->definition());
  ASSERT_EQ(rebuilt->dimension(), 2u);
  for (const std::vector<double>& point :
       {std::vector<double>{0.25, 0.0}, std::vector<double>{0.25, 1.0}}) {
    EXPECT_EQ(rebuilt->Fitness(point).metrics.values(), pairs->Fitness(point).metrics.values());
  }
  EXPECT_NE(pairs->Fitness({0.25, 0.0}).metrics.values(),
            pairs->Fitness({0.25, 1.0}).metrics.values());
}

// Least max rms velocity (it falls as damping rises) with the damping ratio
// c / (2 sqrt(k m)) at most 0.2 in every scenario: the light mass binds, so
// c = 0.4 sqrt(k m_light) = 0.4 sqrt(2500 lbf/in x 50 lbf-s^2/in) = 141.42
// lbf-s/in (600 slug = 50 lbf-s^2/in); the heavy mass alone would allow
// 0.4 sqrt(2500 x 200) = 282.84.
TEST(ScenarioProblem, TheOptimizerFindsTheRobustOptimum) {
  const auto problem =
      MassProblem({{{"max(rms_velocity_in_s)", 1.0, 0.1, {}}},
                   {{"max(damping_ratio)", MetricConstraint::Sense::kMax, 0.2, {}}},
                   {}},
                  2);
  OptimizerOptions options;
  options.starts = 2;
  options.max_evaluations = 400;
  const auto summary = Minimize(*problem, options);
  ASSERT_TRUE(summary.found_feasible) << summary.FullReport();
  const double c = Damping().FromUnit(summary.best_x)[0];
  // COBYLA's xtol_rel 1e-6 on the unit box: 350 x 1e-6 lbf-s/in; 0.01 leaves room.
  EXPECT_NEAR(c, 0.4 * std::sqrt(2500.0 * 50.0), 0.01) << summary.FullReport();
}

}  // namespace
}  // namespace railopt::optim
