#include <railopt/optim/nsga2.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "pareto_problems.h"
#include "stop_after.h"

namespace railopt::optim {
namespace {

using testing::Srn;
using testing::Zdt1;

void ExpectFeasibleAndNonDominated(const ParetoFront& front) {
  for (size_t i = 0; i < front.size(); ++i) {
    EXPECT_TRUE(front.results[i].Feasible(1e-6)) << "design " << i;
    for (size_t j = 0; j < front.size(); ++j) {
      EXPECT_FALSE(Dominates(front.objectives[j], front.objectives[i])) << j << " over " << i;
    }
  }
}

// Exact hypervolume of a front given as a dense sample of its curve: the
// staircase under-estimates the area between samples by at most
// sum(df1 * df2) / 1, i.e. O(1 / samples); with 2e5 samples that is < 1e-5.
double DenseHypervolume(const std::vector<std::vector<double>>& curve,
                        const std::vector<double>& reference) {
  return Hypervolume(curve, reference);
}

// NSGA-II options of a ZDT run: reference point (1.1, 1.1), the usual ZDT
// choice, on two threads (the result does not depend on the thread count).
Nsga2Options ZdtOptions(int population, int max_evaluations, std::uint64_t seed) {
  Nsga2Options options;
  options.population = population;
  options.max_evaluations = max_evaluations;
  options.seed = seed;
  options.reference_point = {1.1, 1.1};
  options.threads = 2;
  return options;
}

TEST(Nsga2, Zdt1ReachesNinetyNinePercentOfTheTrueHypervolume) {
  // Budget: 25,000 evaluations (population 100, 250 generations), Deb 2002's
  // ZDT1 setting. Reference (1.1, 1.1), the usual ZDT choice: true hypervolume
  // r1 r2 - 1/3 = 0.876667.
  Zdt1 problem(30);
  const auto summary = MinimizeNsga2(problem, ZdtOptions(100, 25000, 42));
  const double truth = 1.1 * 1.1 - 1.0 / 3.0;
  EXPECT_EQ(summary.termination, ParetoTermination::kBudgetExhausted) << summary.BriefReport();
  EXPECT_EQ(summary.evaluations, 25000);
  EXPECT_EQ(summary.generations, 250);
  EXPECT_EQ(problem.evaluations() + summary.repeated_evaluations, 25000);  // repeats not computed
  EXPECT_EQ(summary.failed_evaluations, 0);
  EXPECT_LE(summary.front.size(), 100u);
  ExpectFeasibleAndNonDominated(summary.front);
  EXPECT_GE(summary.hypervolume, 0.99 * truth) << summary.BriefReport();
  EXPECT_LE(summary.hypervolume, truth);  // nobody beats the true front
  EXPECT_NEAR(summary.hypervolume, Hypervolume(summary.front.objectives, {1.1, 1.1}), 0.0);
}

TEST(Nsga2, ArchiveFrontIsNeverWorseThanThePopulationFront) {
  Zdt1 problem(30);
  Nsga2Options options;
  options.max_evaluations = 6000;
  options.seed = 5;
  options.reference_point = {1.1, 1.1};
  const auto population = MinimizeNsga2(problem, options);
  options.archive = true;
  const auto archive = MinimizeNsga2(problem, options);
  ExpectFeasibleAndNonDominated(archive.front);
  EXPECT_GE(archive.hypervolume, population.hypervolume);
}

// SRN's true front has three branches (found from the KKT conditions, checked
// below against a brute-force grid): the ridge x1 = -2.5, x2 in [2.5, sqrt(218.75)]
// where both gradients are antiparallel; the g2 boundary x1 = 3 x2 - 10,
// x2 in [2.5, 3.7], down to the constrained minimum of f1 at (1.1, 3.7); and the
// g1 circle x2 = sqrt(225 - x1^2) from x1 = -2.5 past the minimum of f2 on it
// (near x1 = -5; sampled to -8, the dominated tail adds nothing). The
// literature's "x1 = -2.5" describes the first branch only; the grid check
// caught the other two.
std::vector<std::vector<double>> SrnTrueFront() {
  Srn problem;
  std::vector<std::vector<double>> curve;
  const int samples = 200000;
  const double top = std::sqrt(218.75);
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    curve.push_back(problem.Fitness({-2.5, 2.5 + t * (top - 2.5)}).objectives);
    const double x2 = 2.5 + t * 1.2;
    curve.push_back(problem.Fitness({3.0 * x2 - 10.0, x2}).objectives);
    const double x1 = -2.5 - t * 5.5;
    curve.push_back(problem.Fitness({x1, std::sqrt(225.0 - x1 * x1)}).objectives);
  }
  return curve;
}

TEST(Nsga2, SrnTrueFrontAgreesWithBruteForceGrid) {
  // The feasible points of a 1500 x 1500 grid of the box cannot dominate more
  // than the true front, and come within 0.2 % of it (grid step 0.027).
  Srn problem;
  const std::vector<double> r = {250.0, 10.0};
  const double truth = DenseHypervolume(SrnTrueFront(), r);
  std::vector<std::vector<double>> grid;
  const int k = 1500;
  for (int i = 0; i <= k; ++i) {
    for (int j = 0; j <= k; ++j) {
      const auto f = problem.Fitness({-20.0 + 40.0 * i / k, -20.0 + 40.0 * j / k});
      if (f.Feasible(0.0)) grid.push_back(f.objectives);
    }
  }
  const double brute = Hypervolume(grid, r);
  EXPECT_LE(brute, truth * (1.0 + 1e-9));
  EXPECT_GE(brute, truth * 0.998);
}

TEST(Nsga2, ConstrainedSrnReachesNinetyNinePercentOfTheTrueHypervolume) {
  // Budget 10,000 evaluations, population 200 (50 generations). Both
  // constraints are active along the front, so it is only reached through Deb's
  // constrained domination. Why 200: the front is long (f1 from 10 to 224) and
  // nearly straight, so 100 evenly spread designs lose ~0.7 % of the area to the
  // staircase between them whatever the convergence (measured: 98.8-98.9 % over
  // seeds 1-6 with 100, 99.4 % with 200, 99.9 % with archive = true).
  Srn problem;
  Nsga2Options options;
  options.population = 200;
  options.max_evaluations = 10000;
  options.seed = 3;
  options.reference_point = {250.0, 10.0};
  const auto summary = MinimizeNsga2(problem, options);
  const double truth = DenseHypervolume(SrnTrueFront(), options.reference_point);
  ASSERT_TRUE(summary.front.feasible) << summary.BriefReport();
  ExpectFeasibleAndNonDominated(summary.front);
  for (const auto& r : summary.front.results) {
    for (double g : r.constraints) EXPECT_LE(g, options.constraint_tolerance);
  }
  EXPECT_GE(summary.hypervolume, 0.99 * truth) << summary.BriefReport() << " truth " << truth;
  EXPECT_LE(summary.hypervolume, truth * (1.0 + 1e-9));
}

TEST(Nsga2, ThreeObjectiveDtlz2) {
  // DTLZ2, 12 variables, 3 objectives, reference (1.1, 1.1, 1.1): true
  // hypervolume 1.331 - pi/6 = 0.80740. The claim tested is convergence: the
  // designs of the front lie near the unit sphere. The hypervolume of a front of
  // 100 designs on an octant is limited by the gaps between them, and NSGA-II's
  // crowding distance spreads poorly in 3 objectives (the reason NSGA-III
  // exists): measured 87.0 % (population 100), 92.8 % (population 400) and
  // 97.7 % with archive = true (4,597 designs). The bars below (85 % and 95 %)
  // are regression guards under those figures, not a 99 % claim; docs/pareto.md
  // says so.
  testing::Dtlz2 problem(12);
  Nsga2Options options;
  options.population = 100;
  options.max_evaluations = 20000;
  options.seed = 2;
  options.reference_point = {1.1, 1.1, 1.1};
  const double truth = 1.331 - M_PI / 6.0;
  const auto summary = MinimizeNsga2(problem, options);
  ExpectFeasibleAndNonDominated(summary.front);
  // Near the sphere: the median design has (1 + g)^2 < 1.03, g the distance
  // function (measured 1.021 after 200 generations, 1.009 after 1,000: in 3
  // objectives most of the population is non-dominated early, so selection
  // pressure toward the front is weak; a known NSGA-II trait).
  std::vector<double> radius2;
  for (const auto& f : summary.front.objectives) {
    radius2.push_back(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  }
  std::sort(radius2.begin(), radius2.end());
  EXPECT_LT(radius2[radius2.size() / 2], 1.03);
  EXPECT_GE(summary.hypervolume, 0.85 * truth) << summary.BriefReport();
  EXPECT_LE(summary.hypervolume, truth);
  options.archive = true;
  const auto archive = MinimizeNsga2(problem, options);
  EXPECT_GE(archive.hypervolume, 0.95 * truth) << archive.BriefReport();
  EXPECT_LE(archive.hypervolume, truth);
}

TEST(Nsga2, FailedEvaluationsAreWorstPointsNotCrashes) {
  // ZDT1 (10 variables) failing for 0.4 < x1 < 0.5 (a hole in the front) and
  // for x2 > 0.9: the front must skip the hole, hold no failed design, and
  // still reach 99 % of the hypervolume of the front with the hole.
  Zdt1 problem(10, 0.4, 0.5, 0.9);
  Nsga2Options options;
  options.max_evaluations = 15000;
  options.seed = 8;
  options.reference_point = {1.1, 1.1};
  const auto summary = MinimizeNsga2(problem, options);
  EXPECT_GT(summary.failed_evaluations, 100) << "the test must hit the failure region";
  ASSERT_TRUE(summary.front.feasible);
  ExpectFeasibleAndNonDominated(summary.front);
  for (size_t i = 0; i < summary.front.size(); ++i) {
    EXPECT_TRUE(summary.front.results[i].ok());
    const double x1 = summary.front.points[i][0];
    EXPECT_FALSE(x1 > 0.4 && x1 < 0.5) << x1;
  }
  std::vector<std::vector<double>> curve;
  for (int i = 0; i <= 200000; ++i) {
    const double f1 = i / 200000.0;
    if (f1 > 0.4 && f1 < 0.5) continue;
    curve.push_back({f1, 1.0 - std::sqrt(f1)});
  }
  const double truth = DenseHypervolume(curve, options.reference_point);
  EXPECT_GE(summary.hypervolume, 0.99 * truth) << summary.BriefReport() << " truth " << truth;
}

TEST(Nsga2, EveryEvaluationFailingIsReportedNotThrown) {
  Zdt1 problem(5, -1.0, 2.0, 2.0);  // fails everywhere
  Nsga2Options options;
  options.population = 20;
  options.max_evaluations = 100;
  options.reference_point = {1.1, 1.1};
  const auto summary = MinimizeNsga2(problem, options);
  EXPECT_EQ(summary.termination, ParetoTermination::kNoFeasiblePoint);
  EXPECT_EQ(summary.failed_evaluations, 100);
  EXPECT_TRUE(summary.front.empty());
  EXPECT_EQ(summary.hypervolume, 0.0);
}

void ExpectSameFront(const ParetoSummary& a, const ParetoSummary& b) {
  ASSERT_EQ(a.front.size(), b.front.size());
  for (size_t i = 0; i < a.front.size(); ++i) {
    EXPECT_EQ(a.front.points[i], b.front.points[i]) << "design " << i;  // bitwise
    EXPECT_EQ(a.front.objectives[i], b.front.objectives[i]) << "design " << i;
  }
  EXPECT_EQ(a.hypervolume, b.hypervolume);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(Nsga2, SameSeedSameFrontForOneAndTwoThreads) {
  for (const bool constrained : {false, true}) {
    Zdt1 zdt(30);
    Srn srn;
    const Problem& problem = constrained ? static_cast<const Problem&>(srn) : zdt;
    Nsga2Options options;
    options.max_evaluations = 4000;
    options.seed = 77;
    options.reference_point =
        constrained ? std::vector<double>{250.0, 10.0} : std::vector<double>{1.1, 1.1};
    options.threads = 1;
    const auto one = MinimizeNsga2(problem, options);
    options.threads = 2;
    const auto two = MinimizeNsga2(problem, options);
    ExpectSameFront(one, two);
    options.seed = 78;  // and the seed matters
    const auto other = MinimizeNsga2(problem, options);
    EXPECT_NE(one.hypervolume, other.hypervolume);
  }
}

TEST(Nsga2, BasicThreadSafetyProblemsAreClonedPerThread) {
  // A kBasic problem: the batch evaluator must give each thread its own
  // instance, and the front must equal that of the same function declared kConstant.
  testing::ExclusiveZdt1 basic(10);
  Zdt1 constant(10);
  const Nsga2Options options = ZdtOptions(40, 2000, 1);
  const auto a = MinimizeNsga2(basic, options);
  const auto b = MinimizeNsga2(constant, options);
  EXPECT_EQ(basic.overlaps(), 0);
  ExpectSameFront(a, b);
}

// The small ZDT1 runs of the reuse and stop tests: 50 generations of 40.
Nsga2Options SmallRunOptions(std::uint64_t seed) { return ZdtOptions(40, 2000, seed); }

// A child that repeats an evaluated design takes that result: the model is
// called less, and nothing else changes (front, counts, failures), and the
// designs computed are those of the run without reuse, each once.
TEST(Nsga2, RepeatedDesignsAreNotComputedAgainAndChangeNothingElse) {
  Nsga2Options options = SmallRunOptions(5);
  options.crossover_probability = 0.5;  // more copied parents: more repeats
  auto run = [&options](bool reuse, std::vector<std::vector<double>>* computed) {
    options.reuse_repeated_designs = reuse;
    Zdt1 zdt(10, 0.6, 0.65, 2.0);               // with failures, so failed repeats are reused too
    testing::StopAfter problem(zdt, 1L << 40);  // never stops: records the points
    const auto summary = Nsga2(problem, options).Run();
    *computed = problem.points();
    return summary;
  };
  std::vector<std::vector<double>> with_reuse, without_reuse;
  const auto a = run(true, &with_reuse);
  const auto b = run(false, &without_reuse);
  ExpectSameFront(a, b);
  EXPECT_EQ(a.evaluations, 2000);
  EXPECT_EQ(b.evaluations, 2000);
  EXPECT_EQ(a.failed_evaluations, b.failed_evaluations);
  EXPECT_GT(a.failed_evaluations, 0);
  EXPECT_EQ(b.repeated_evaluations, 0);
  EXPECT_GT(a.repeated_evaluations, 0) << "this setup copies parents unchanged";
  EXPECT_EQ(without_reuse.size(), 2000u);
  EXPECT_EQ(static_cast<int>(with_reuse.size()) + a.repeated_evaluations, 2000);
  // Every design computed with reuse is one the run without it computed, and
  // the run with reuse computes each design once.
  const std::set<std::vector<double>> distinct_with(with_reuse.begin(), with_reuse.end());
  const std::set<std::vector<double>> distinct_without(without_reuse.begin(), without_reuse.end());
  EXPECT_EQ(distinct_with.size(), with_reuse.size());
  EXPECT_EQ(distinct_with, distinct_without);
  EXPECT_NE(a.BriefReport().find("repeated designs not computed again"), std::string::npos)
      << a.BriefReport();
}

// The problem's stop request in the middle of generation 3 (after 100 of its
// 40 + 40 + 40 evaluations): nothing more is evaluated, the children evaluated
// so far count, and the run ends as stopped with the front of what it made.
TEST(Nsga2, ProblemStopRequestEndsTheRunWithoutFurtherEvaluations) {
  for (const bool archive : {false, true}) {
    Nsga2Options options = SmallRunOptions(3);
    options.threads = 1;
    options.reuse_repeated_designs = false;  // every evaluation reaches the problem
    options.archive = archive;
    Zdt1 zdt(10);
    testing::StopAfter problem(zdt, 100);
    const auto summary = Nsga2(problem, options).Run();
    EXPECT_EQ(summary.termination, ParetoTermination::kStopped) << summary.message;
    EXPECT_NE(summary.message.find("stopped on request"), std::string::npos) << summary.message;
    EXPECT_EQ(problem.evaluations(), 100);
    EXPECT_EQ(problem.after_stop(), 0);
    EXPECT_EQ(summary.evaluations, 100);
    EXPECT_EQ(summary.failed_evaluations, 0);
    EXPECT_EQ(summary.generations, 2) << "the third generation did not complete";
    EXPECT_FALSE(summary.front.empty());
    ExpectFeasibleAndNonDominated(summary.front);
  }
  // On two threads at most the evaluation in flight on the other thread ends.
  Nsga2Options options = SmallRunOptions(3);
  Zdt1 zdt(10);
  testing::StopAfter problem(zdt, 100);
  const auto summary = Nsga2(problem, options).Run();
  EXPECT_EQ(summary.termination, ParetoTermination::kStopped);
  EXPECT_LE(problem.after_stop(), 1);
  EXPECT_EQ(summary.evaluations + 0L, problem.evaluations() + summary.repeated_evaluations);
}

// Stopped inside the initial population: the front is that of the points it
// evaluated, or empty with kNoFeasiblePoint when it evaluated none.
TEST(Nsga2, StopRequestDuringTheInitialPopulation) {
  Nsga2Options options = SmallRunOptions(3);
  options.threads = 1;
  Zdt1 zdt(10);
  testing::StopAfter some(zdt, 7);
  const auto summary = Nsga2(some, options).Run();
  EXPECT_EQ(summary.termination, ParetoTermination::kStopped);
  EXPECT_EQ(summary.evaluations, 7);
  EXPECT_EQ(summary.generations, 0);
  EXPECT_FALSE(summary.front.empty());
  testing::StopAfter none(zdt, 0);
  const auto nothing = Nsga2(none, options).Run();
  EXPECT_EQ(nothing.termination, ParetoTermination::kNoFeasiblePoint);
  EXPECT_EQ(nothing.evaluations, 0);
  EXPECT_EQ(none.evaluations(), 0);
  EXPECT_TRUE(nothing.front.empty());
  EXPECT_NE(nothing.message.find("no design evaluated"), std::string::npos) << nothing.message;
}

// A caller's own predicate, asked between generations, ends the run the same way.
TEST(Nsga2, CallerStopRequestEndsTheRunWithTheFrontSoFar) {
  Zdt1 problem(10);
  Nsga2Options options;
  options.population = 20;
  options.max_evaluations = 2000;
  options.reuse_repeated_designs = false;
  Nsga2 run(problem, options);
  run.set_stop_request([&problem] { return problem.evaluations() >= 100; });
  const auto summary = run.Run();
  EXPECT_EQ(summary.termination, ParetoTermination::kStopped);
  EXPECT_EQ(summary.generations, 5);
  EXPECT_EQ(summary.evaluations, 100);
  EXPECT_FALSE(summary.front.empty());
}

TEST(Nsga2, InvalidOptionsAreUserErrors) {
  Zdt1 problem(5);
  std::string error;
  Nsga2Options options;
  options.population = 10;  // not a multiple of 4
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("multiple of 4"), std::string::npos);
  EXPECT_THROW(Nsga2(problem, options), UserError);
  options = Nsga2Options{};
  options.max_evaluations = 50;
  EXPECT_FALSE(options.IsValid(&error));
  options = Nsga2Options{};
  options.crossover_eta = 0.0;
  EXPECT_FALSE(options.IsValid(&error));
  options = Nsga2Options{};
  options.reference_point = {1.0};  // two objectives
  EXPECT_THROW(Nsga2(problem, options), UserError);
  testing::TwoSpheres spheres;  // fine
  EXPECT_NO_THROW(Nsga2(spheres, Nsga2Options{}));
}

}  // namespace
}  // namespace railopt::optim
