// The correction surface of multi-fidelity refinement (kernel ridge regression
// with an RBF kernel, dlib) and the problem it corrects; NSGA-II's warm start.
#include <railopt/optim/correction_surface.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pareto_problems.h"
#include <railopt/optim/corrected_problem.h>
#include <railopt/optim/nsga2.h>

namespace railopt::optim {
namespace {

// n points uniformly in the unit square.
std::vector<std::vector<double>> RandomPoints(size_t n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> points(n);
  for (auto& p : points) p = {unit(random), unit(random)};
  return points;
}

// A smooth log ratio, as a time/linear discrepancy over two variables varies.
double SmoothRatio(const std::vector<double>& x) {
  return 0.1 * std::sin(3.0 * x[0]) + 0.05 * x[1] * x[1];
}

TEST(CorrectionSurface, FitsASmoothFunctionFromFortySamples) {
  const auto points = RandomPoints(40, 7);
  std::vector<double> values;
  for (const auto& p : points) values.push_back(SmoothRatio(p));
  const CorrectionSurface surface = CorrectionSurface::Fit(points, values);
  EXPECT_EQ(surface.samples(), 40u);
  EXPECT_GT(surface.gamma(), 0.0);
  // At new points inside the samples' spread: the function varies by 0.15 over
  // the box, and 40 noise-free samples of it in 2-D pin it to a few 1e-3 (the
  // LOO estimate says the same); 0.01 is a tenth of its range.
  double worst = 0.0;
  for (const auto& p : RandomPoints(200, 8)) {
    if (p[0] < 0.1 || p[0] > 0.9 || p[1] < 0.1 || p[1] > 0.9) continue;
    worst = std::max(worst, std::fabs(surface(p) - SmoothRatio(p)));
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(surface.loo_rms(), 0.01);
  // The same samples, the same surface.
  const CorrectionSurface again = CorrectionSurface::Fit(points, values);
  EXPECT_EQ(again({0.3, 0.6}), surface({0.3, 0.6}));
}

TEST(CorrectionSurface, NeverClaimsMoreThanTheSamplesShow) {
  const std::vector<std::vector<double>> points = {{0.1, 0.1}, {0.2, 0.1}, {0.3, 0.2}, {0.4, 0.2}};
  const std::vector<double> values = {0.0, 0.1, 0.2, 0.3};  // a slope the RBF cannot extend
  const CorrectionSurface surface = CorrectionSurface::Fit(points, values);
  for (const std::vector<double>& far : {std::vector<double>{1.0, 1.0}, {0.0, 1.0}, {0.9, 0.3}}) {
    EXPECT_GE(surface(far), 0.0);
    EXPECT_LE(surface(far), 0.3);
  }
}

TEST(CorrectionSurface, FewOrEqualSamplesGiveTheirMean) {
  EXPECT_EQ(CorrectionSurface()({0.5}), 0.0);
  const CorrectionSurface two = CorrectionSurface::Fit({{0.1}, {0.9}}, {0.2, 0.4});
  EXPECT_DOUBLE_EQ(two({0.5}), 0.3);
  EXPECT_EQ(two.gamma(), 0.0);
  const CorrectionSurface flat = CorrectionSurface::Fit({{0.1}, {0.5}, {0.9}}, {0.2, 0.2, 0.2});
  EXPECT_DOUBLE_EQ(flat({0.7}), 0.2);
}

// ZDT1's objectives as metrics, for the corrected problem: f1 and f2, and a
// constraint f1 <= 0.8.
class MetricZdt1 final : public Problem {
 public:
  std::string name() const override { return "zdt1-metrics"; }
  size_t dimension() const override { return 2; }
  std::vector<double> lower_bounds() const override { return {0.0, 0.0}; }
  std::vector<double> upper_bounds() const override { return {1.0, 1.0}; }
  size_t objective_count() const override { return 2; }
  size_t constraint_count() const override { return 1; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    FitnessResult r = inner_.Fitness(x);
    r.metrics.Add("f1", r.objectives[0]);
    r.metrics.Add("f2", r.objectives[1]);
    r.constraints = {Bound().Value(r.objectives[0])};
    return r;
  }
  static MetricConstraint Bound() {
    MetricConstraint c;
    c.metric = "f1";
    c.bound = 0.8;
    return c;
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<MetricZdt1>(); }

 private:
  testing::Zdt1 inner_{2};
};

TEST(CorrectedProblem, CorrectsTheObjectiveAndConstraintOfEachCorrectedMetric) {
  // f1 reads 10 % high everywhere: log ratio log(1.1), a constant surface.
  const CorrectionSurface high = CorrectionSurface::Fit({{0.0, 0.0}}, {std::log(1.1)});
  CorrectedProblem corrected(std::make_unique<MetricZdt1>(), {"f1", "f2"}, {MetricZdt1::Bound()},
                             {{"f1", high}});
  const std::vector<double> x = {0.75, 0.0};
  const FitnessResult plain = MetricZdt1().Fitness(x);
  const FitnessResult r = corrected.Clone()->Fitness(x);
  EXPECT_EQ(r.metrics.Get("f1"), plain.metrics.Get("f1"));  // the cheap model's value stays
  EXPECT_DOUBLE_EQ(r.metrics.Get(CorrectedMetricName("f1")), 0.75 * 1.1);
  EXPECT_DOUBLE_EQ(r.objectives[0], 0.75 * 1.1);
  EXPECT_EQ(r.objectives[1], plain.objectives[1]);  // f2 has no correction
  EXPECT_LT(plain.constraints[0], 0.0);             // 0.75 <= 0.8 ...
  // ... but 0.825 is not (1e-12: the rounding of 0.75 * 1.1 - 0.8, cancelled to 0.025)
  EXPECT_NEAR(r.constraints[0], (0.825 - 0.8) / 0.8, 1e-12);
  EXPECT_EQ(r.metrics.Find(CorrectedMetricName("f2")), nullptr);
}

TEST(Nsga2, InitialPointsReplaceTheFirstMembersOfGenerationZero) {
  // A problem that records the points of its first batch.
  struct Recording final : Problem {
    mutable std::vector<std::vector<double>> seen;
    std::string name() const override { return "recording"; }
    size_t dimension() const override { return 2; }
    std::vector<double> lower_bounds() const override { return {0.0, 0.0}; }
    std::vector<double> upper_bounds() const override { return {1.0, 1.0}; }
    size_t objective_count() const override { return 2; }
    FitnessResult Fitness(const std::vector<double>& x) const override {
      seen.push_back(x);
      FitnessResult r;
      r.objectives = {x[0], 1.0 - x[0] + x[1]};
      return r;
    }
    ThreadSafety thread_safety() const override { return ThreadSafety::kNone; }
    std::unique_ptr<Problem> Clone() const override { return nullptr; }
  } problem;
  Nsga2Options options;
  options.population = 8;
  options.max_evaluations = 8;
  options.threads = 1;
  options.initial_points = {{0.125, 0.5}, {0.875, 0.25}};
  Nsga2(problem, options).Run();
  ASSERT_EQ(problem.seen.size(), 8u);
  EXPECT_EQ(problem.seen[0], options.initial_points[0]);
  EXPECT_EQ(problem.seen[1], options.initial_points[1]);
  options.initial_points = {{1.5, 0.0}};
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("unit box"), std::string::npos);
}

}  // namespace
}  // namespace railopt::optim
