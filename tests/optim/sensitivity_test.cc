// Sensitivity estimators against functions whose indices are known exactly:
// the Ishigami function (Ishigami and Homma 1990), linear models, correlated
// inputs as a group, Morris effects of linear and product functions; the
// distributions and the copula against closed forms.
#include <railopt/optim/sensitivity.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <railopt/optim/distributions.h>

// Distribution parameters are given with designated initializers naming only
// the fields a distribution takes; GCC 12 flags every omitted field although
// each has a default member initializer.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace railopt::optim {
namespace {

using Function = std::function<double(const std::vector<double>&)>;

std::vector<double> Evaluate(const std::vector<std::vector<double>>& points, const Function& f) {
  std::vector<double> values;
  values.reserve(points.size());
  for (const auto& x : points) values.push_back(f(x));
  return values;
}

std::vector<std::vector<size_t>> Singletons(size_t k) {
  std::vector<std::vector<size_t>> factors;
  for (size_t i = 0; i < k; ++i) factors.push_back({i});
  return factors;
}

// An estimate agrees with the exact index when it lies within 1.5 interval
// widths (about three standard errors of the bootstrap: ~99.7 % each), and
// the interval is tight for the sample size (width below `width`).
void ExpectIndex(double estimate, const Interval& ci, double exact, double width,
                 const std::string& what) {
  EXPECT_LE(ci.lower, estimate) << what;
  EXPECT_GE(ci.upper, estimate) << what;
  EXPECT_LT(ci.upper - ci.lower, width) << what;
  EXPECT_NEAR(estimate, exact, 1.5 * (ci.upper - ci.lower)) << what;
}

// f = sin x1 + a sin^2 x2 + b x3^4 sin x1 on U(-pi, pi)^3, a = 7, b = 0.1:
// V1 = (1 + b pi^4 / 5)^2 / 2, V2 = a^2 / 8, V13 = 8 b^2 pi^8 / 225, V3 = 0,
// V = V1 + V2 + V13 (Saltelli et al. 2008, Global Sensitivity Analysis, 4.9).
TEST(Sobol, IshigamiIndicesAreTheAnalyticOnes) {
  constexpr double a = 7.0, b = 0.1, pi = std::numbers::pi;
  const double v1 = 0.5 * std::pow(1.0 + b * std::pow(pi, 4) / 5.0, 2);
  const double v2 = a * a / 8.0, v13 = 8.0 * b * b * std::pow(pi, 8) / 225.0;
  const double v = v1 + v2 + v13;
  const auto plan = MakeSaltelliPlan(16384, Singletons(3), 3, 11);
  ASSERT_EQ(plan.points.size(), 16384u * 5u);
  const auto values = Evaluate(plan.points, [&](const std::vector<double>& u) {
    const double x1 = -pi + 2 * pi * u[0], x2 = -pi + 2 * pi * u[1], x3 = -pi + 2 * pi * u[2];
    return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
  });
  const SobolEstimate e = EstimateSobol(plan, values, {200, 0.95, 5});
  ASSERT_TRUE(e.defined);
  EXPECT_EQ(e.rows_used, 16384u);
  EXPECT_NEAR(e.variance, v, 0.02 * v);  // sd of a 32768-sample variance ~1 % here
  const double first[] = {v1 / v, v2 / v, 0.0}, total[] = {(v1 + v13) / v, v2 / v, v13 / v};
  for (size_t i = 0; i < 3; ++i) {
    ExpectIndex(e.factors[i].first, e.factors[i].first_ci, first[i], 0.05, "S" + std::to_string(i));
    ExpectIndex(e.factors[i].total, e.factors[i].total_ci, total[i], 0.05,
                "ST" + std::to_string(i));
  }
}

// y = x1 + 2 x2 + 3 x3 with standard normal inputs: S_i = ST_i = a_i^2 / 14.
TEST(Sobol, ALinearModelsIndicesAreItsVarianceShares) {
  const auto plan = MakeSaltelliPlan(8192, Singletons(3), 3, 2);
  const auto values = Evaluate(plan.points, [](const std::vector<double>& u) {
    return NormalQuantile(u[0]) + 2 * NormalQuantile(u[1]) + 3 * NormalQuantile(u[2]);
  });
  const SobolEstimate e = EstimateSobol(plan, values, {300, 0.95, 1});
  ASSERT_TRUE(e.defined);
  for (size_t i = 0; i < 3; ++i) {
    const double exact = std::pow(static_cast<double>(i + 1), 2) / 14.0;
    ExpectIndex(e.factors[i].first, e.factors[i].first_ci, exact, 0.06, "S");
    ExpectIndex(e.factors[i].total, e.factors[i].total_ci, exact, 0.06, "ST");
  }
}

TEST(Sobol, FailedPointsDropTheirRowAndAConstantOutputHasNoIndices) {
  auto plan = MakeSaltelliPlan(100, Singletons(2), 2, 3);
  auto values = Evaluate(plan.points, [](const std::vector<double>& u) { return u[0]; });
  values[plan.ab(1, 7)] = std::nan("");
  values[plan.b(9)] = std::nan("");
  EXPECT_EQ(EstimateSobol(plan, values, {10, 0.95, 1}).rows_used, 98u);
  const std::vector<double> constant(plan.points.size(), 2.0);
  EXPECT_FALSE(EstimateSobol(plan, constant, {10, 0.95, 1}).defined);
}

TEST(Sobol, TheSaltelliPlanTakesEachFactorsColumnsFromB) {
  const auto plan = MakeSaltelliPlan(5, {{0, 2}, {1}}, 3, 4);
  for (size_t j = 0; j < 5; ++j) {
    const auto &a = plan.points[plan.a(j)], &b = plan.points[plan.b(j)];
    const auto& ab0 = plan.points[plan.ab(0, j)];
    const auto& ab1 = plan.points[plan.ab(1, j)];
    EXPECT_EQ(ab0, (std::vector<double>{b[0], a[1], b[2]}));
    EXPECT_EQ(ab1, (std::vector<double>{a[0], b[1], a[2]}));
    for (double u : a) EXPECT_TRUE(u > 0.0 && u < 1.0);
    EXPECT_NE(a, b);
  }
}

// y = x1 + x2 + x3, standard normal, corr(x1, x2) = 0.5: Var y = 4, of which
// Var(x1 + x2) = 3; the group {x1, x2} has S = ST = 3/4 and x3 has 1/4.
TEST(Sobol, CorrelatedInputsCarryTheIndexOfTheirGroup) {
  std::vector<std::unique_ptr<Distribution>> marginals;
  for (int i = 0; i < 3; ++i)
    marginals.push_back(MakeDistribution("normal", {.mean = 0, .std = 1}));
  const JointDistribution joint(std::move(marginals), {{0, 1, 0.5}});
  ASSERT_EQ(joint.groups(), (std::vector<std::vector<size_t>>{{0, 1}, {2}}));
  const auto plan = MakeSaltelliPlan(8192, joint.groups(), 3, 9);
  std::vector<double> values;
  double product = 0.0;
  for (const auto& u : plan.points) {
    const auto x = joint.Values(u);
    values.push_back(x[0] + x[1] + x[2]);
    product += x[0] * x[1];
  }
  EXPECT_NEAR(product / static_cast<double>(plan.points.size()), 0.5, 0.02);  // corr of N(0, 1)s
  const SobolEstimate e = EstimateSobol(plan, values, {300, 0.95, 2});
  ASSERT_TRUE(e.defined);
  ExpectIndex(e.factors[0].first, e.factors[0].first_ci, 0.75, 0.06, "S{x1,x2}");
  ExpectIndex(e.factors[0].total, e.factors[0].total_ci, 0.75, 0.06, "ST{x1,x2}");
  ExpectIndex(e.factors[1].first, e.factors[1].first_ci, 0.25, 0.06, "S x3");
  ExpectIndex(e.factors[1].total, e.factors[1].total_ci, 0.25, 0.06, "ST x3");
}

// Elementary effects of y = 2 x1 - 5 x2 + 0 x3 are the coefficients exactly.
TEST(Morris, ALinearFunctionsEffectsAreItsCoefficients) {
  const auto plan = MakeMorrisPlan(20, 4, 3, 7);
  ASSERT_EQ(plan.points.size(), 20u * 4u);
  EXPECT_DOUBLE_EQ(plan.delta, 2.0 / 3.0);
  for (const auto& x : plan.points) {
    for (double v : x) EXPECT_TRUE(v >= 0.0 && v <= 1.0);
  }
  const auto values = Evaluate(plan.points, [](const std::vector<double>& x) {
    return 2.0 * x[0] - 5.0 * x[1] + 0.0 * x[2];
  });
  const auto m = EstimateMorris(plan, values, {100, 0.95, 1});
  const double coefficient[] = {2.0, -5.0, 0.0};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m[i].effects, 20u);
    EXPECT_NEAR(m[i].mu, coefficient[i], 1e-12);
    EXPECT_NEAR(m[i].mu_star, std::fabs(coefficient[i]), 1e-12);
    EXPECT_NEAR(m[i].sigma, 0.0, 1e-12);
  }
}

// y = x1 x2: the effect of x1 is x2 (and of x2, x1), which varies: sigma > 0;
// x3 does nothing: mu* = 0.
TEST(Morris, InteractionsShowAsSpread) {
  const auto plan = MakeMorrisPlan(50, 4, 3, 8);
  const auto values =
      Evaluate(plan.points, [](const std::vector<double>& x) { return x[0] * x[1]; });
  const auto m = EstimateMorris(plan, values, {200, 0.95, 1});
  EXPECT_GT(m[0].sigma, 0.1);
  EXPECT_GT(m[1].sigma, 0.1);
  EXPECT_EQ(m[2].mu_star, 0.0);
  EXPECT_LE(m[0].mu_star_ci.lower, m[0].mu_star);
  EXPECT_GE(m[0].mu_star_ci.upper, m[0].mu_star);
}

TEST(Statistics, MomentsAndType7Quantiles) {
  std::vector<double> values;
  for (int i = 1; i <= 100; ++i) values.push_back(i);
  values.push_back(std::nan(""));  // failed evaluations are left out
  const SampleStatistics s = Statistics(values);
  EXPECT_EQ(s.count, 100u);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  EXPECT_NEAR(s.std, std::sqrt(100.0 * 101.0 / 12.0), 1e-12);  // n(n+1)/12 for 1..n
  EXPECT_DOUBLE_EQ(s.q05, 1.0 + 0.05 * 99.0);
  EXPECT_DOUBLE_EQ(s.q50, 50.5);
  EXPECT_DOUBLE_EQ(s.q95, 1.0 + 0.95 * 99.0);
}

// Reference values of Phi^-1 (to 16 digits, e.g. scipy.special.ndtri).
TEST(Distributions, TheNormalQuantileIsAccurateToRoundingEverywhere) {
  EXPECT_EQ(NormalQuantile(0.5), 0.0);
  // AS 241's relative error is ~1e-16: allow a few units in the last place.
  for (const auto& [p, z] :
       {std::pair{0.975, 1.959963984540054}, std::pair{0.025, -1.9599639845400545},
        std::pair{1e-10, -6.361340902404056}, std::pair{1e-300, -37.0470962993612}}) {
    EXPECT_NEAR(NormalQuantile(p), z, 1e-15 * std::fabs(z)) << p;
  }
  for (double p = 1e-12; p < 1.0; p = p < 0.5 ? p * 3.0 : 1.0 - (1.0 - p) / 3.0) {
    EXPECT_NEAR(NormalCdf(NormalQuantile(p)), p, 1e-13 * std::min(p, 1.0 - p) + 1e-16) << p;
    if (1.0 - p < 1e-9) break;
  }
}

TEST(Distributions, QuantilesMomentsAndBoundsAreTheClosedForms) {
  const auto u = MakeDistribution("uniform", {.lower = 2.0, .upper = 6.0});
  EXPECT_EQ(u->Quantile(0.25), 3.0);
  EXPECT_DOUBLE_EQ(u->StandardDeviation(), 4.0 / std::sqrt(12.0));
  const auto t = MakeDistribution("triangular", {.lower = 0.0, .upper = 4.0, .mode = 1.0});
  EXPECT_DOUBLE_EQ(t->Cdf(1.0), 0.25);
  EXPECT_DOUBLE_EQ(t->Quantile(0.25), 1.0);
  EXPECT_DOUBLE_EQ(t->Mean(), 5.0 / 3.0);
  for (double x : {0.3, 1.0, 2.5, 3.9}) EXPECT_NEAR(t->Quantile(t->Cdf(x)), x, 1e-12);
  // Lognormal by its own mean and std: the median is mean / sqrt(1 + cv^2),
  // and the mean of its quantiles over (0, 1) is the mean (midpoint rule,
  // 1e6 points: the tail beyond 1 - 5e-7 holds ~1e-5 of the mean).
  const auto l = MakeDistribution("lognormal", {.mean = 2.0, .std = 0.5});
  EXPECT_NEAR(l->Quantile(0.5), 2.0 / std::sqrt(1.0 + 0.0625), 1e-14);
  double mean = 0.0;
  constexpr int kPoints = 1000000;
  for (int i = 0; i < kPoints; ++i) mean += l->Quantile((i + 0.5) / kPoints) / kPoints;
  EXPECT_NEAR(mean, 2.0, 1e-4);
  EXPECT_EQ(l->lower(), 0.0);
  EXPECT_TRUE(std::isinf(MakeDistribution("normal", {.mean = 0, .std = 1})->upper()));
  EXPECT_EQ(MakeDistribution("weibull", {}), nullptr);
  EXPECT_THROW(MakeDistribution("normal", {.mean = 1.0, .std = 0.0}), std::invalid_argument);
  EXPECT_THROW(MakeDistribution("lognormal", {.mean = -1.0, .std = 1.0}), std::invalid_argument);
  EXPECT_THROW(MakeDistribution("triangular", {.lower = 0, .upper = 1, .mode = 2}),
               std::invalid_argument);
}

TEST(Distributions, ACorrelationMatrixThatIsNotPositiveDefiniteIsRefused) {
  auto normals = [] {
    std::vector<std::unique_ptr<Distribution>> m;
    for (int i = 0; i < 3; ++i) m.push_back(MakeDistribution("normal", {.mean = 0, .std = 1}));
    return m;
  };
  EXPECT_THROW(JointDistribution(normals(), {{0, 1, 0.9}, {0, 2, 0.9}, {1, 2, -0.9}}),
               std::invalid_argument);
  EXPECT_THROW(JointDistribution(normals(), {{0, 0, 0.5}}), std::invalid_argument);
  EXPECT_THROW(JointDistribution(normals(), {{0, 1, 1.0}}), std::invalid_argument);
  const JointDistribution independent(normals(), {});
  EXPECT_FALSE(independent.correlated());
  EXPECT_EQ(independent.Values({0.5, 0.975, 0.025})[1], NormalQuantile(0.975));
}

}  // namespace
}  // namespace railopt::optim
