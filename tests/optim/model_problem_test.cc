#include <railopt/optim/model_problem.h>

#include <gtest/gtest.h>

#include <cmath>

#include <railopt/analytic/oscillator_model.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/optimizer.h>

namespace railopt::optim {
namespace {

// min rms velocity (falls as damping rises) s.t. damping ratio <= 0.2 over
// c in [-100, 2000] lb-s/in (c <= 0 is unstable: failed points). With
// m = 1200 slug = 100 lbf-s^2/in and k = 2500 lb/in the optimum is
// c = 0.2 * 2 sqrt(k m) = 200 lb-s/in.
std::unique_ptr<ModelProblem> DampingProblem() {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  DesignSpace space({Variable{"oscillator.damping", -100.0, 2000.0, Variable::Scale::kLinear, {}}});
  std::vector<ObjectiveTerm> objective = {{"rms_velocity_in_s", 1.0, 0.1, {}}};
  std::vector<MetricConstraint> constraints = {
      {"damping_ratio", MetricConstraint::Sense::kMax, 0.2, {}}};
  const ParameterSet copy = base;
  return std::make_unique<ModelProblem>(std::move(model), copy, space, objective, constraints);
}

TEST(ModelProblem, FindsTheAnalyticOptimumThroughFailedPoints) {
  const auto problem = DampingProblem();
  OptimizerOptions options;
  options.starts = 4;
  options.max_evaluations = 800;
  const auto summary = Minimize(*problem, options);
  ASSERT_TRUE(summary.found_feasible) << summary.FullReport();
  const double c = problem->space().FromUnit(summary.best_x)[0];
  EXPECT_NEAR(c, 200.0, 0.05) << summary.FullReport();
  EXPECT_NEAR(summary.best.metrics.Get("damping_ratio"), 0.2, 1e-4);
}

// Exact gradients through the unit-box map (linear and log) against central
// differences of the problem's own fitness.
TEST(ModelProblem, ExactGradientsMatchFiniteDifferences) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  DesignSpace space(
      {Variable{"oscillator.damping", 10.0, 2000.0, Variable::Scale::kLog, {}},
       Variable{"oscillator.stiffness", 500.0, 5000.0, Variable::Scale::kLinear, {}}});
  const ParameterSet copy = base;
  ModelProblem problem(std::move(model), copy, space, {{"rms_displacement_in", 2.0, 0.1, {}}},
                       {{"damping_ratio", MetricConstraint::Sense::kMax, 0.2, {}},
                        {"natural_frequency_hz", MetricConstraint::Sense::kMin, 0.5, {}}});
  ASSERT_TRUE(problem.has_gradient());
  const std::vector<double> u = {0.37, 0.61};
  std::vector<double> g;
  std::vector<std::vector<double>> jac;
  ASSERT_TRUE(problem.Gradient(u, &g, &jac));
  // Step 1e-6 in the unit box: truncation O(h^2) ~ 1e-12, roundoff ~ 1e-16/h ~ 1e-10.
  const double h = 1e-6;
  for (size_t j = 0; j < 2; ++j) {
    auto plus = u, minus = u;
    plus[j] += h;
    minus[j] -= h;
    const auto fp = problem.Fitness(plus), fm = problem.Fitness(minus);
    EXPECT_NEAR(g[j], (fp.objective - fm.objective) / (2 * h), 1e-6 * std::fabs(g[j]) + 1e-12);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(jac[i][j], (fp.constraints[i] - fm.constraints[i]) / (2 * h),
                  1e-6 * std::fabs(jac[i][j]) + 1e-10);
    }
  }
}

TEST(ModelProblem, GradientDriversUseTheExactGradient) {
  // Same optimum as with finite differences, at far fewer evaluations.
  auto make = [] { return DampingProblem(); };
  const auto problem = make();
  ASSERT_TRUE(problem->has_gradient());
  OptimizerOptions options;
  options.algorithm = "nlopt:LD_SLSQP";
  options.starts = 2;
  options.max_evaluations = 400;
  const auto summary = Minimize(*problem, options);
  ASSERT_TRUE(summary.found_feasible) << summary.FullReport();
  EXPECT_NEAR(problem->space().FromUnit(summary.best_x)[0], 200.0, 0.05);
}

TEST(ModelProblem, UnknownKeyAndUnknownMetricAreRejectedBeforeEvaluating) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  EXPECT_THROW(ModelProblem(model->Clone(), ParameterSet(&model->schema()),
                            DesignSpace({Variable{"oscillator.nope", 0, 1, {}, {}}}),
                            {{"rms_velocity_in_s", 1, 1, {}}}, {}),
               UserError);
  auto second = model->Clone();
  ParameterSet second_base(&second->schema());
  EXPECT_THROW(ModelProblem(std::move(second), second_base,
                            DesignSpace({Variable{"oscillator.damping", 1, 2, {}, {}}}),
                            {{"rms_accel_g", 1, 1, {}}}, {}),
               UserError);
}

TEST(ModelProblem, BoundOutsideTheKeysValidRangeIsRejected) {
  auto model = std::make_unique<analytic::OscillatorModel>();
  ParameterSet base(&model->schema());
  try {
    ModelProblem(std::move(model), base,
                 DesignSpace({Variable{"oscillator.mass", -5.0, 10.0, {}, {}}}),
                 {{"rms_velocity_in_s", 1, 1, {}}}, {});
    FAIL() << "expected a UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("oscillator.mass"), std::string::npos);
  }
}

TEST(BatchEvaluator, ResultsInInputOrderForAnyThreadCount) {
  const auto problem = DampingProblem();
  std::vector<std::vector<double>> points;
  for (int i = 0; i <= 100; ++i) points.push_back({i / 100.0});
  const auto one = BatchEvaluator(*problem, 1).Evaluate(points);
  const auto two = BatchEvaluator(*problem, 2).Evaluate(points);
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].ok(), two[i].ok());
    if (one[i].ok()) {
      EXPECT_EQ(one[i].objective, two[i].objective);
    }
  }
  EXPECT_FALSE(one[0].ok()) << "c = -100 is unstable";
}

}  // namespace
}  // namespace railopt::optim
