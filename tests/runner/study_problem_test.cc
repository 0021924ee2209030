#include <railopt/runner/design/study_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/runner/design/design_evaluator.h>

namespace railopt::runner {
namespace {

const std::string kParetoGains = "studies/pareto-ride-power.toml";
const std::string kOptimizeGains = "studies/optimize-gains.toml";

// The study's model, its `set` and a design, evaluated without the problem:
// what the problem's fitness must reproduce.
Metrics MetricsOfGains(const std::vector<std::string>& sets, const std::vector<double>& gains) {
  std::vector<Assignment> overrides;
  for (const auto& text : sets) overrides.push_back(ParseOverride(text));
  const DesignEvaluator model("studies/vehicle.toml", overrides);
  const CaseResult result = model.Evaluate(
      {{"control.cv", gains[0], SourceLocation{}}, {"control.ca", gains[1], SourceLocation{}}});
  EXPECT_TRUE(result.evaluation.ok()) << result.evaluation.reason;
  return result.evaluation.metrics;
}

const std::vector<std::string> kParetoSet = {"control.law=local", "actuator.dynamics=ideal",
                                             "solver.compute_critical_speed=false"};

TEST(StudyProblem, ParetoStudyGivesItsVariablesObjectivesAndConstraints) {
  const StudyProblem problem(kParetoGains);
  EXPECT_EQ(problem.dimension(), 2u);
  EXPECT_EQ(problem.get_nobj(), 2u);
  EXPECT_EQ(problem.get_nic(), 2u);
  EXPECT_EQ(problem.get_nec(), 0u);
  EXPECT_EQ(problem.objective_names(),
            (std::vector<std::string>{"rms_front_accel_g", "avg_power_kw"}));
  ASSERT_EQ(problem.constraints().size(), 2u);
  EXPECT_EQ(problem.constraints()[0].metric, "rms_rear_stroke_in");
  EXPECT_EQ(problem.constraints()[0].sense, optim::MetricConstraint::Sense::kMax);
  EXPECT_DOUBLE_EQ(problem.constraints()[0].bound, 0.5);
  EXPECT_TRUE(problem.terms().empty()) << "a pareto study's [objective] is not its search";
  const auto [lower, upper] = problem.get_bounds();
  EXPECT_EQ(lower, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(upper, (std::vector<double>{1.0, 1.0}));
  const StudyProblem physical(kParetoGains, {}, Coordinates::kPhysical);
  EXPECT_EQ(physical.get_bounds().second, (std::vector<double>{30000.0, 3000.0}));
}

TEST(StudyProblem, FitnessIsTheStudysMetricsAtThePoint) {
  const StudyProblem problem(kParetoGains);
  const std::vector<double> f = problem.fitness({0.3, 0.13});
  const Metrics m = MetricsOfGains(kParetoSet, problem.ToValues({0.3, 0.13}));
  ASSERT_EQ(f.size(), 4u);
  // Same model, same parameters: the same floating-point operations.
  EXPECT_DOUBLE_EQ(f[0], m.Get("rms_front_accel_g"));
  EXPECT_DOUBLE_EQ(f[1], m.Get("avg_power_kw"));
  EXPECT_DOUBLE_EQ(f[2], (m.Get("rms_rear_stroke_in") - 0.5) / 0.5);
  EXPECT_DOUBLE_EQ(f[3], (m.Get("rms_front_stroke_in") - 0.5) / 0.5);
}

TEST(StudyProblem, BatchFitnessRowsEqualFitnessOnThreads) {
  const StudyProblem problem(kParetoGains, {}, Coordinates::kUnitBox, 2);
  const std::vector<std::vector<double>> points = {
      {0.0, 0.0}, {0.3, 0.13}, {1.0, 1.0}, {0.7, 0.2}, {0.05, 0.9}};
  std::vector<double> flat;
  for (const auto& x : points) flat.insert(flat.end(), x.begin(), x.end());
  const std::vector<double> batch = problem.batch_fitness(flat);
  ASSERT_EQ(batch.size(), points.size() * 4);
  for (size_t i = 0; i < points.size(); ++i) {
    const std::vector<double> f = problem.fitness(points[i]);
    for (size_t j = 0; j < f.size(); ++j) EXPECT_EQ(batch[i * 4 + j], f[j]) << i << "," << j;
  }
  EXPECT_THROW(problem.batch_fitness({0.1, 0.2, 0.3}), UserError);
}

TEST(StudyProblem, PhysicalCoordinatesAreTheKeysValuesOfTheSamePoint) {
  // A study with log-scaled variables: the map is not linear.
  const StudyProblem unit("studies/pareto-full-car-pneumatic.toml");
  const StudyProblem physical("studies/pareto-full-car-pneumatic.toml", {}, Coordinates::kPhysical);
  const std::vector<double> u = {0.4, 0.2, 0.5, 0.3, 0.6, 0.1, 0.5};
  const std::vector<double> values = unit.ToValues(u);
  EXPECT_NEAR(values[2], 0.00003 * std::pow(1000.0, 0.5), 1e-12) << "actuator.kf, log scale";
  EXPECT_EQ(physical.ToValues(values), values);
  const std::vector<double> a = unit.fitness(u), b = physical.fitness(values);
  ASSERT_EQ(a.size(), 2u + 7u);
  // The physical point maps back to u within rounding of the log and power.
  for (size_t j = 0; j < a.size(); ++j) EXPECT_NEAR(a[j], b[j], 1e-9 * (1.0 + std::fabs(a[j])));
}

TEST(StudyProblem, SetsApplyAsTheyDoToTheStudy) {
  const std::vector<std::string> slower = {"operation.speed_mph=60"};
  const StudyProblem problem(kParetoGains, {ParseOverride(slower[0])});
  std::vector<std::string> sets = kParetoSet;
  sets.push_back(slower[0]);
  const Metrics m = MetricsOfGains(sets, problem.ToValues({0.3, 0.13}));
  const std::vector<double> f = problem.fitness({0.3, 0.13});
  EXPECT_DOUBLE_EQ(f[0], m.Get("rms_front_accel_g"));
  EXPECT_LT(f[0], StudyProblem(kParetoGains).fitness({0.3, 0.13})[0]) << "60 mph rides better";
}

TEST(StudyProblem, OptimizeStudyIsItsWeightedObjective) {
  const StudyProblem problem(kOptimizeGains);
  EXPECT_EQ(problem.get_nobj(), 1u);
  EXPECT_EQ(problem.objective_names(), std::vector<std::string>{"objective"});
  ASSERT_EQ(problem.terms().size(), 1u);
  EXPECT_EQ(problem.terms()[0].metric, "rms_front_accel_g");
  const Metrics m = MetricsOfGains(kParetoSet, problem.ToValues({0.3, 0.13}));
  EXPECT_DOUBLE_EQ(problem.fitness({0.3, 0.13})[0], m.Get("rms_front_accel_g") / 0.05);
}

TEST(StudyProblem, CopiesEvaluateAlike) {
  const StudyProblem problem(kParetoGains);
  StudyProblem copy(problem);
  EXPECT_EQ(copy.fitness({0.5, 0.5}), problem.fitness({0.5, 0.5}));
  StudyProblem assigned;
  assigned = copy;
  EXPECT_EQ(assigned.get_name(), problem.get_name());
  EXPECT_EQ(assigned.fitness({0.5, 0.5}), problem.fitness({0.5, 0.5}));
}

TEST(StudyProblem, FailedPointIsTheFailedValueEverywhere) {
  const StudyProblem problem(kParetoGains);
  const auto failed = optim::FitnessResult::Failed(EvaluationStatus::kUnstable, "unstable");
  EXPECT_EQ(problem.FitnessVector(failed), (std::vector<double>{1e6, 1e6, 1e6, 1e6}));
}

TEST(StudyProblem, StudyWithoutObjectivesIsAClearError) {
  for (const std::string study : {"studies/sweep-gains.toml", "studies/vehicle.toml"}) {
    try {
      StudyProblem problem(study);
      ADD_FAILURE() << study << ": no error";
    } catch (const UserError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(study), std::string::npos) << what;
      EXPECT_NE(what.find("a problem needs the objectives of an optimize or pareto study"),
                std::string::npos)
          << what;
    }
  }
  EXPECT_THROW(StudyProblem(kParetoGains, {ParseOverride("control.nonsense=1")}), UserError);
}

}  // namespace
}  // namespace railopt::runner
