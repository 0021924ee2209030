#include <railopt/optim/epsilon_constraint.h>

#include <gtest/gtest.h>

#include <cmath>

#include "pareto_problems.h"
#include <railopt/optim/nsga2.h>

namespace railopt::optim {
namespace {

using testing::Srn;
using testing::TwoSpheres;
using testing::Zdt1;

void ExpectNonDominated(const ParetoFront& front) {
  for (size_t i = 0; i < front.size(); ++i) {
    for (size_t j = 0; j < front.size(); ++j) {
      EXPECT_FALSE(Dominates(front.objectives[j], front.objectives[i])) << j << " over " << i;
    }
  }
}

// The same front design by design, bitwise: how a run's result may not depend
// on its threads or on the problem's thread safety.
void ExpectSameDesigns(const ParetoSummary& a, const ParetoSummary& b) {
  ASSERT_EQ(a.front.size(), b.front.size());
  for (size_t i = 0; i < a.front.size(); ++i) EXPECT_EQ(a.front.points[i], b.front.points[i]);
}

EpsilonConstraintOptions SpheresOptions(const std::string& algorithm, int levels) {
  EpsilonConstraintOptions options;
  options.subproblem.algorithm = algorithm;
  options.subproblem.starts = 1;
  options.levels = levels;
  options.max_evaluations = 500 * (levels + 2);
  options.reference_point = {2.5, 2.5};
  return options;
}

// Hypervolume of the ideal eps-constraint front of the spheres: the true front
// points at f2 = each eps level, the levels evenly spaced over [0, 2].
double IdealStaircase(int levels) {
  std::vector<std::vector<double>> points;
  for (int i = 0; i < levels; ++i) {
    const double f2 = 2.0 * i / (levels - 1);
    points.push_back({std::pow(std::sqrt(2.0) - std::sqrt(f2), 2), f2});
  }
  return Hypervolume(points, {2.5, 2.5});
}

TEST(EpsilonConstraint, SmoothConvexFrontIsFoundPointByPoint) {
  // Two spheres (n = 2): the front is sqrt(f1) + sqrt(f2) = sqrt(2), f1 in [0, 2].
  // Every design must lie on it (subproblems converged to 1e-3 in the front's
  // equation); the hypervolume must be that of the ideal staircase through the
  // true front at the eps levels to the subproblem accuracy (relative 1e-4 for
  // SLSQP, measured 1.3e-5; 3e-4 for COBYLA, whose linear models stop short of
  // the optimum on this curved front, measured 1.0e-4), and with 80
  // levels reach 99 % of the true hypervolume r1 r2 - 2/3. (Evenly spaced eps
  // levels leave wide gaps in f1 where the front is steep: measured 98.97 % with
  // 40 levels, as the ideal 40-level staircase itself gives.)
  TwoSpheres problem(2);
  const double truth = 2.5 * 2.5 - 2.0 / 3.0;
  EXPECT_GE(IdealStaircase(80), 0.99 * truth);
  for (const std::string algorithm : {"nlopt:LN_COBYLA", "nlopt:LD_SLSQP"}) {
    const double accuracy = algorithm == "nlopt:LN_COBYLA" ? 3e-4 : 1e-4;
    const auto options = SpheresOptions(algorithm, 80);
    const auto summary = MinimizeEpsilonConstraint(problem, options);
    ASSERT_EQ(summary.termination, ParetoTermination::kCompleted) << algorithm << "\n"
                                                                  << summary.FullReport();
    EXPECT_GE(summary.front.size(), 78u) << algorithm;
    EXPECT_LE(summary.evaluations, options.max_evaluations) << algorithm;
    ExpectNonDominated(summary.front);
    for (const auto& f : summary.front.objectives) {
      EXPECT_NEAR(std::sqrt(f[0]) + std::sqrt(f[1]), std::sqrt(2.0), 1e-3) << algorithm;
    }
    EXPECT_NEAR(summary.hypervolume, IdealStaircase(80), accuracy * truth) << algorithm;
    EXPECT_GE(summary.hypervolume, 0.99 * truth) << algorithm << ": " << summary.BriefReport();
    EXPECT_LE(summary.hypervolume, truth * (1.0 + 1e-6)) << algorithm;
  }
}

TEST(EpsilonConstraint, EpsLevelsSpanThePayoffRangeEvenly) {
  // On the spheres the f2 values of the front are the eps levels (the eps
  // constraint is active): evenly spaced over the payoff range [0, 2]. Each
  // anchor may add a design within solver tolerance of its end level's (both
  // non-dominated, e.g. (0, 2) and (2.5e-9, 1.99986) with Ipopt). Ipopt
  // subproblems run one at a time (MUMPS is not thread-safe) and are checked here.
  TwoSpheres problem(2);
  for (const std::string algorithm : {"nlopt:LD_SLSQP", "ipopt"}) {
    const auto summary = MinimizeEpsilonConstraint(problem, SpheresOptions(algorithm, 11));
    EXPECT_EQ(summary.termination, ParetoTermination::kCompleted) << algorithm;
    EXPECT_GE(summary.front.size(), 11u) << algorithm << "\n" << summary.FullReport();
    EXPECT_LE(summary.front.size(), 13u) << algorithm << "\n" << summary.FullReport();
    for (int i = 0; i < 11; ++i) {
      const double level = 0.2 * i;
      bool hit = false;
      for (const auto& f : summary.front.objectives) hit = hit || std::fabs(f[1] - level) < 1e-4;
      EXPECT_TRUE(hit) << algorithm << ": no design at eps level " << level << "\n"
                       << summary.FullReport();
    }
    ExpectNonDominated(summary.front);
  }
}

TEST(EpsilonConstraint, ConstrainedSrnMatchesNsga2OnEqualBudget) {
  // SRN's front ends on both constraints. Epsilon-constraint with COBYLA on
  // 10,000 evaluations must give a feasible non-dominated front whose
  // hypervolume is within 1 % of NSGA-II's on the same budget (the methods are
  // compared on equal budgets, as the study reports them).
  Srn problem;
  EpsilonConstraintOptions options;
  options.subproblem.algorithm = "nlopt:LN_COBYLA";
  options.subproblem.starts = 2;
  options.levels = 60;
  options.max_evaluations = 10000;
  options.reference_point = {250.0, 10.0};
  const auto eps = MinimizeEpsilonConstraint(problem, options);
  ASSERT_TRUE(eps.front.feasible) << eps.FullReport();
  ExpectNonDominated(eps.front);
  for (const auto& r : eps.front.results) {
    for (double g : r.constraints) EXPECT_LE(g, options.subproblem.constraint_tolerance);
  }
  Nsga2Options nsga;
  nsga.population = 200;
  nsga.max_evaluations = 10000;
  nsga.reference_point = options.reference_point;
  const auto ga = MinimizeNsga2(problem, nsga);
  EXPECT_GE(eps.hypervolume, 0.99 * ga.hypervolume) << eps.BriefReport() << "\n"
                                                    << ga.BriefReport();
}

TEST(EpsilonConstraint, ThreeObjectivesGiveParetoOptimalDesigns) {
  // Three squared distances in the plane to (0,0), (1,1), (1,0): the Pareto set
  // is their triangle. Every design found must lie in it (to 1e-3).
  TwoSpheres problem(2, true);
  EpsilonConstraintOptions options;
  options.subproblem.algorithm = "nlopt:LN_COBYLA";
  options.levels = 6;
  options.max_evaluations = 2000 * 39;
  options.reference_point = {3.0, 3.0, 3.0};
  const auto summary = MinimizeEpsilonConstraint(problem, options);
  ASSERT_EQ(summary.termination, ParetoTermination::kCompleted) << summary.FullReport();
  EXPECT_EQ(summary.generations, 36);
  EXPECT_GE(summary.front.size(), 15u);
  ExpectNonDominated(summary.front);
  for (const auto& x : summary.front.points) {
    // Triangle (0,0), (1,0), (1,1): 0 <= y <= x <= 1.
    EXPECT_GE(x[1], -1e-3);
    EXPECT_LE(x[1], x[0] + 1e-3);
    EXPECT_LE(x[0], 1.0 + 1e-3);
  }
  EXPECT_GT(summary.hypervolume, 0.0);
}

TEST(EpsilonConstraint, SameResultForOneAndTwoThreads) {
  Srn problem;
  EpsilonConstraintOptions options;
  options.subproblem.starts = 2;
  options.levels = 10;
  options.max_evaluations = 6000;
  options.reference_point = {250.0, 10.0};
  options.threads = 1;
  const auto one = MinimizeEpsilonConstraint(problem, options);
  options.threads = 2;
  const auto two = MinimizeEpsilonConstraint(problem, options);
  ExpectSameDesigns(one, two);
  EXPECT_EQ(one.hypervolume, two.hypervolume);
  EXPECT_EQ(one.evaluations, two.evaluations);
}

TEST(EpsilonConstraint, BasicThreadSafetyProblemsNeverShareAnInstance) {
  testing::ExclusiveZdt1 basic(4);
  Zdt1 constant(4);
  EpsilonConstraintOptions options;
  options.levels = 8;
  options.max_evaluations = 10 * 1000;
  options.threads = 2;
  const auto a = MinimizeEpsilonConstraint(basic, options);
  const auto b = MinimizeEpsilonConstraint(constant, options);
  EXPECT_EQ(basic.overlaps(), 0);
  ExpectSameDesigns(a, b);
}

TEST(EpsilonConstraint, FailedEvaluationsAreInfeasiblePoints) {
  // ZDT1 (5 variables) failing for x2 > 0.5: away from the front (x2..x5 = 0),
  // so the subproblems must step around it.
  Zdt1 problem(5, 2.0, 2.0, 0.5);
  EpsilonConstraintOptions options;
  options.subproblem.starts = 3;
  options.subproblem.seed = 4;
  options.levels = 10;
  options.max_evaluations = 12 * 3000;
  options.reference_point = {1.1, 1.1};
  const auto summary = MinimizeEpsilonConstraint(problem, options);
  EXPECT_GT(summary.failed_evaluations, 0) << "the test must hit the failure region";
  ASSERT_TRUE(summary.front.feasible);
  for (const auto& r : summary.front.results) EXPECT_TRUE(r.ok());
  ExpectNonDominated(summary.front);
}

TEST(EpsilonConstraint, InvalidInputIsAUserError) {
  TwoSpheres problem(2);
  EpsilonConstraintOptions options;
  options.levels = 1;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THROW(MinimizeEpsilonConstraint(problem, options), UserError);
  options = EpsilonConstraintOptions{};
  options.subproblem.algorithm = "nlopt:NOPE";
  EXPECT_THROW(MinimizeEpsilonConstraint(problem, options), UserError);
  options = EpsilonConstraintOptions{};
  options.max_evaluations = 10;  // fewer than one per run
  EXPECT_THROW(MinimizeEpsilonConstraint(problem, options), UserError);
  options = EpsilonConstraintOptions{};
  options.reference_point = {1, 1, 1};
  EXPECT_THROW(MinimizeEpsilonConstraint(problem, options), UserError);
}

}  // namespace
}  // namespace railopt::optim
