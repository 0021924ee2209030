#include <railopt/optim/pareto.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace railopt::optim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

FitnessResult Point(std::vector<double> f, std::vector<double> g = {}) {
  FitnessResult r;
  r.objectives = std::move(f);
  r.constraints = std::move(g);
  return r;
}

std::vector<std::vector<double>> RandomPoints(size_t count, size_t m, std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::vector<std::vector<double>> points(count, std::vector<double>(m));
  for (auto& p : points) {
    // A coarse grid of values makes ties and duplicates likely.
    for (auto& f : p) f = static_cast<double>(generator() % 8) / 8.0;
  }
  return points;
}

// Hypervolume by inclusion-exclusion over every subset (the union of the boxes
// [p, r]): an independent computation for small sets.
double InclusionExclusion(const std::vector<std::vector<double>>& points,
                          const std::vector<double>& r) {
  const size_t n = points.size(), m = r.size();
  double total = 0.0;
  for (size_t mask = 1; mask < (size_t{1} << n); ++mask) {
    std::vector<double> corner(m, -kInf);
    int bits = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!(mask & (size_t{1} << i))) continue;
      ++bits;
      for (size_t k = 0; k < m; ++k) corner[k] = std::max(corner[k], points[i][k]);
    }
    double volume = 1.0;
    for (size_t k = 0; k < m; ++k) volume *= std::max(0.0, r[k] - corner[k]);
    total += (bits % 2 == 1 ? 1.0 : -1.0) * volume;
  }
  return total;
}

TEST(Pareto, Dominates) {
  EXPECT_TRUE(Dominates({1, 2}, {1, 3}));
  EXPECT_TRUE(Dominates({0, 0, 0}, {1, 1, 1}));
  EXPECT_FALSE(Dominates({1, 2}, {1, 2}));  // equal: neither dominates
  EXPECT_FALSE(Dominates({1, 3}, {2, 2}));  // trade-off
  EXPECT_FALSE(Dominates({2, 2}, {1, 3}));
}

TEST(Pareto, ConstrainedDominationRanksFeasibleThenViolationThenFailed) {
  const double tol = 1e-9;
  const auto feasible_good = Point({0, 0}, {-1});
  const auto feasible_bad = Point({1, 1}, {0});
  const auto slightly = Point({-5, -5}, {0.1});
  const auto badly = Point({-9, -9}, {0.5, 0.5});
  const auto failed = FitnessResult::Failed(EvaluationStatus::kUnstable, "unstable");
  EXPECT_TRUE(ConstrainedDominates(feasible_good, feasible_bad, tol));
  EXPECT_FALSE(ConstrainedDominates(feasible_bad, feasible_good, tol));
  // A feasible point beats an infeasible one whatever their objectives.
  EXPECT_TRUE(ConstrainedDominates(feasible_bad, slightly, tol));
  EXPECT_FALSE(ConstrainedDominates(slightly, feasible_bad, tol));
  // Lower total violation wins among infeasible points (0.1 < 1.0).
  EXPECT_TRUE(ConstrainedDominates(slightly, badly, tol));
  EXPECT_FALSE(ConstrainedDominates(badly, slightly, tol));
  // Failed evaluations are worst, and do not dominate each other.
  EXPECT_TRUE(ConstrainedDominates(badly, failed, tol));
  EXPECT_FALSE(ConstrainedDominates(failed, badly, tol));
  EXPECT_FALSE(ConstrainedDominates(failed, failed, tol));
  // A NaN objective counts as failed.
  EXPECT_TRUE(ConstrainedDominates(badly, Point({std::nan(""), 0.0}), tol));
  EXPECT_DOUBLE_EQ(TotalViolation(badly, tol), 1.0);
  EXPECT_EQ(TotalViolation(feasible_bad, tol), 0.0);
  EXPECT_EQ(TotalViolation(failed, tol), kInf);
}

// Fronts are correct when nobody inside a front dominates another member and
// every member of front r > 0 is dominated by a member of front r - 1.
template <typename Dominance>
void ExpectValidFronts(const std::vector<std::vector<size_t>>& fronts, size_t total,
                       Dominance dominates) {
  size_t seen = 0;
  for (size_t r = 0; r < fronts.size(); ++r) {
    seen += fronts[r].size();
    EXPECT_TRUE(std::is_sorted(fronts[r].begin(), fronts[r].end()));
    for (size_t a : fronts[r]) {
      for (size_t b : fronts[r]) EXPECT_FALSE(dominates(a, b)) << "front " << r;
      if (r == 0) continue;
      bool beaten = false;
      for (size_t b : fronts[r - 1]) beaten = beaten || dominates(b, a);
      EXPECT_TRUE(beaten) << "point " << a << " of front " << r;
    }
  }
  EXPECT_EQ(seen, total);
}

TEST(Pareto, NonDominatedSortMatchesBruteForce) {
  for (size_t m : {2, 3}) {
    const auto points = RandomPoints(200, m, 17 + m);
    const auto fronts = NonDominatedSort(points);
    EXPECT_GT(fronts.size(), 3u);
    ExpectValidFronts(fronts, points.size(),
                      [&](size_t a, size_t b) { return Dominates(points[a], points[b]); });
  }
}

TEST(Pareto, ConstrainedNonDominatedSortMatchesBruteForce) {
  const auto objectives = RandomPoints(300, 2, 5);
  std::mt19937_64 generator(9);
  std::vector<FitnessResult> results;
  for (const auto& f : objectives) {
    const auto kind = generator() % 4;
    if (kind == 0) {
      results.push_back(FitnessResult::Failed(EvaluationStatus::kNonFinite, "nan"));
    } else if (kind == 1) {
      results.push_back(Point(f, {static_cast<double>(generator() % 5) / 4.0 + 0.25}));
    } else {
      results.push_back(Point(f, {-1.0}));
    }
  }
  const double tol = 1e-9;
  const auto fronts = NonDominatedSort(results, tol);
  ExpectValidFronts(fronts, results.size(), [&](size_t a, size_t b) {
    return ConstrainedDominates(results[a], results[b], tol);
  });
  // Failed points are the last front, infeasible ones come after every feasible one.
  for (size_t i : fronts.back()) EXPECT_FALSE(results[i].ok());
  for (size_t i : fronts.front()) EXPECT_TRUE(results[i].Feasible(tol));
}

TEST(Pareto, CrowdingDistanceByHand) {
  // Four points on a line f2 = 3 - f1: extremes infinite, interior ones the
  // normalized gap of their neighbours, summed over both objectives.
  const std::vector<std::vector<double>> f = {{0, 3}, {1, 2}, {3, 0}, {2, 1}};
  const auto d = CrowdingDistance(f, {0, 1, 2, 3});
  EXPECT_EQ(d[0], kInf);
  EXPECT_EQ(d[2], kInf);
  EXPECT_DOUBLE_EQ(d[1], 2.0 / 3.0 + 2.0 / 3.0);  // neighbours (0,3) and (2,1)
  EXPECT_DOUBLE_EQ(d[3], 2.0 / 3.0 + 2.0 / 3.0);  // neighbours (1,2) and (3,0)
  // A sub-front is crowded among its own members only.
  const auto sub = CrowdingDistance(f, {1, 3});
  EXPECT_EQ(sub[0], kInf);
  EXPECT_EQ(sub[1], kInf);
  // Failed points (no objectives) get 0.
  const auto none = CrowdingDistance({{}, {}}, {0, 1});
  EXPECT_EQ(none[0], 0.0);
}

TEST(Pareto, Hypervolume2dByHand) {
  // Staircase (1,3), (2,2), (3,1) against (4,4): 3 + 2 + 1 = 6; a dominated
  // point, a duplicate and points outside the reference box change nothing.
  const std::vector<double> r = {4, 4};
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 3}, {2, 2}, {3, 1}}, r), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{3, 1}, {3, 3}, {1, 3}, {2, 2}, {2, 2}, {5, 0}, {0, 4}}, r), 6.0);
  EXPECT_DOUBLE_EQ(Hypervolume({}, r), 0.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{-1, -1}}, r), 25.0);
  EXPECT_DOUBLE_EQ(Hypervolume({{2}}, {5}), 3.0);
}

TEST(Pareto, Hypervolume3dByHand) {
  // One box: 1 x 2 x 3.
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 1, 1}}, {2, 3, 4}), 6.0);
  // Two boxes of 4 and 2 overlapping in a unit cube: 5.
  EXPECT_DOUBLE_EQ(Hypervolume({{0, 0, 1}, {1, 1, 0}}, {2, 2, 2}), 5.0);
  // Three axis points of the unit staircase against (2,2,2): each box 1 x 2 x 2
  // = 4... by inclusion-exclusion 3*4 - 3*2 + 1 = 7.
  EXPECT_DOUBLE_EQ(Hypervolume({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {2, 2, 2}), 7.0);
  EXPECT_THROW(Hypervolume({{1, 1, 1, 1}}, {2, 2, 2, 2}), UserError);
}

TEST(Pareto, HypervolumeMatchesInclusionExclusion) {
  std::mt19937_64 generator(3);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t m = 2 + static_cast<size_t>(trial % 2);
    const size_t count = 1 + generator() % 9;
    std::vector<std::vector<double>> points(count, std::vector<double>(m));
    for (auto& p : points) {
      for (auto& f : p) f = static_cast<double>(generator() % 1000) / 1000.0;
    }
    const std::vector<double> r(m, 0.9);  // some points fall outside
    EXPECT_NEAR(Hypervolume(points, r), InclusionExclusion(points, r), 1e-12) << "trial " << trial;
  }
}

TEST(Pareto, FrontIsNonDominatedFeasibleAndDeduplicated) {
  const double tol = 1e-9;
  std::vector<std::vector<double>> x = {{0}, {1}, {2}, {3}, {4}, {5}, {6}};
  std::vector<FitnessResult> r = {
      Point({1, 3}),
      Point({2, 2}),
      Point({2, 2}),         // duplicate objectives: kept once (the first, x = 1)
      Point({3, 3}),         // dominated
      Point({0, 0}, {1.0}),  // dominates all, but infeasible
      FitnessResult::Failed(EvaluationStatus::kUnstable, "unstable"),
      Point({3, 1}),
  };
  const auto front = ParetoFront::FromEvaluations(x, r, tol);
  ASSERT_TRUE(front.feasible);
  ASSERT_EQ(front.size(), 3u);
  EXPECT_EQ(front.points[0], std::vector<double>{0});
  EXPECT_EQ(front.points[1], std::vector<double>{1});
  EXPECT_EQ(front.points[2], std::vector<double>{6});
  for (size_t i = 0; i < front.size(); ++i) {
    for (size_t j = 0; j < front.size(); ++j) {
      EXPECT_FALSE(Dominates(front.objectives[i], front.objectives[j]));
    }
  }
  // With no feasible point the least-violating designs stand in.
  const auto none = ParetoFront::FromEvaluations(
      {{0}, {1}, {2}}, {Point({1, 1}, {0.5}), Point({0, 0}, {0.2}), Point({2, 2}, {0.2})}, tol);
  EXPECT_FALSE(none.feasible);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none.points[0], std::vector<double>{1});
  const auto empty = ParetoFront::FromEvaluations(
      {{0}}, {FitnessResult::Failed(EvaluationStatus::kUnstable, "unstable")}, tol);
  EXPECT_TRUE(empty.empty());
  EXPECT_FALSE(empty.feasible);
}

TEST(Pareto, LargeFrontIsNonDominated) {
  // Many random points: the one-pass lexicographic filter against brute force.
  for (size_t m : {2, 3}) {
    std::mt19937_64 generator(m);
    std::vector<std::vector<double>> x, f;
    std::vector<FitnessResult> r;
    for (int i = 0; i < 2000; ++i) {
      std::vector<double> p(m);
      for (auto& v : p) v = static_cast<double>(generator() % 100000) / 1000.0;
      x.push_back({static_cast<double>(i)});
      f.push_back(p);
      r.push_back(Point(p));
    }
    const auto front = ParetoFront::FromEvaluations(x, r, 1e-9);
    size_t expected = 0;
    for (size_t i = 0; i < f.size(); ++i) {
      bool dominated = false;
      for (size_t j = 0; j < f.size() && !dominated; ++j) dominated = Dominates(f[j], f[i]);
      expected += dominated ? 0 : 1;
    }
    EXPECT_EQ(front.size(), expected);  // values on a grid of 1e5: duplicates are rare
    for (const auto& a : front.objectives) {
      for (const auto& b : f) EXPECT_FALSE(Dominates(b, a));
    }
  }
}

// Normalized sums on the front {(0, 10), (2, 3), (4, 2), (10, 0)}: 1, 0.5,
// 0.6, 1: the knee is the second design; a front without spread in an
// objective counts only the others, and a tie takes the first.
TEST(Pareto, KneeIsTheLeastSumOfNormalizedObjectives) {
  EXPECT_EQ(KneeIndex({{0.0, 10.0}, {2.0, 3.0}, {4.0, 2.0}, {10.0, 0.0}}), 1u);
  EXPECT_EQ(KneeIndex({{4.0, 2.0}, {2.0, 3.0}, {0.0, 10.0}, {10.0, 0.0}}), 1u);
  EXPECT_EQ(KneeIndex({{1.0, 5.0, 7.0}, {1.0, 0.0, 9.0}, {1.0, 4.0, 0.0}}), 2u);
  EXPECT_EQ(KneeIndex({{0.0, 1.0}, {1.0, 0.0}}), 0u);
  EXPECT_EQ(KneeIndex({}), 0u);
}

TEST(Pareto, ReferencePointChecks) {
  EXPECT_EQ(CheckReferencePoint({}, 2), "");
  EXPECT_EQ(CheckReferencePoint({1, 1}, 2), "");
  EXPECT_NE(CheckReferencePoint({1}, 2), "");
  EXPECT_NE(CheckReferencePoint({1, kInf}, 2), "");
  EXPECT_NE(CheckReferencePoint({1, 1, 1, 1}, 4), "");
}

// The method a study file names and the summary reports, and the
// terminations: contracts, so spelled out.
TEST(ParetoNamesTest, MethodAndTerminationNames) {
  EXPECT_STREQ(ToString(ParetoMethod::kNsga2), "nsga2");
  EXPECT_STREQ(ToString(ParetoMethod::kEpsilon), "epsilon");
  EXPECT_EQ(EnumFromName(EnumNames(ParetoMethod{}), "epsilon"), ParetoMethod::kEpsilon);
  std::string names;
  for (const ParetoTermination termination :
       {ParetoTermination::kBudgetExhausted, ParetoTermination::kCompleted,
        ParetoTermination::kStopped, ParetoTermination::kNoFeasiblePoint})
    names += std::string(names.empty() ? "" : " ") + ToString(termination);
  EXPECT_EQ(names, "budget-exhausted completed stopped no-feasible-point");
}

}  // namespace
}  // namespace railopt::optim
