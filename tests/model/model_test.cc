// Tests of src/model/model.*: the Metrics container (shared and owned names)
// and the evaluation status names.
#include <railopt/model/model.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace railopt {
namespace {

std::shared_ptr<const Metrics::NameList> ThreeNames() {
  return Metrics::MakeNameList({"rms_front_accel_g", "rms_rear_stroke_in", "power_kw"});
}

TEST(MetricsTest, FollowingTheExpectedListSharesItsNames) {
  const auto names = ThreeNames();
  Metrics m(names);
  m.Add("rms_front_accel_g", 0.05);
  m.Add("rms_rear_stroke_in", 0.4);
  m.Add("power_kw", 12.0);
  EXPECT_TRUE(m.shares_names());
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(&m.name(1), &(*names)[1]);  // the list's own string, not a copy
  EXPECT_EQ(m.Get("rms_rear_stroke_in"), 0.4);
  EXPECT_EQ(m.Find("absent"), nullptr);
  std::vector<std::string> seen;
  double sum = 0.0;
  for (const auto& [name, value] : m.items()) {
    seen.push_back(name);
    sum += value;
  }
  EXPECT_EQ(seen, *names);
  EXPECT_DOUBLE_EQ(sum, 12.45);
}

TEST(MetricsTest, AShortEvaluationKeepsItsPrefix) {
  Metrics m(ThreeNames());
  m.Add("rms_front_accel_g", 0.05);
  EXPECT_TRUE(m.shares_names());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.items().size(), 1u);
  EXPECT_EQ(m.name(0), "rms_front_accel_g");
  EXPECT_EQ(m.Find("power_kw"), nullptr);
}

TEST(MetricsTest, DepartingFromTheListOwnsTheNamesAndKeepsTheOrder) {
  Metrics m(ThreeNames());
  m.Add("rms_front_accel_g", 0.05);
  m.Add("power_kw", 12.0);  // skips rms_rear_stroke_in
  m.Add("extra_metric_g", 1.0);
  m.Add("rms_rear_stroke_in", 0.4);
  EXPECT_FALSE(m.shares_names());
  const std::vector<std::string> expected = {"rms_front_accel_g", "power_kw", "extra_metric_g",
                                             "rms_rear_stroke_in"};
  ASSERT_EQ(m.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(m.name(i), expected[i]);
  EXPECT_EQ(m.values(), (std::vector<double>{0.05, 12.0, 1.0, 0.4}));
  EXPECT_EQ(m.Get("extra_metric_g"), 1.0);
}

TEST(MetricsTest, WithoutAListEveryNameIsOwned) {
  Metrics m;
  m.Add("a_g", 1.0);
  m.Add("b_g", 2.0);
  EXPECT_FALSE(m.shares_names());
  EXPECT_EQ(m.name(1), "b_g");
  EXPECT_EQ(m.Get("a_g"), 1.0);
}

TEST(MetricsTest, CopiesAndMovesKeepNamesAndValues) {
  Metrics m(ThreeNames());
  m.Add("rms_front_accel_g", 0.05);
  Metrics copy = m;
  Metrics moved = std::move(m);
  EXPECT_EQ(copy.name(0), "rms_front_accel_g");
  EXPECT_EQ(moved.Get("rms_front_accel_g"), 0.05);
  EXPECT_TRUE(moved.shares_names());
}

TEST(MetricsTest, AllFiniteNamesTheFirstBadMetric) {
  Metrics m(ThreeNames());
  m.Add("rms_front_accel_g", 0.05);
  m.Add("rms_rear_stroke_in", std::numeric_limits<double>::quiet_NaN());
  std::string bad;
  EXPECT_FALSE(m.AllFinite(&bad));
  EXPECT_EQ(bad, "rms_rear_stroke_in");
}

TEST(MetricsDeathTest, AMetricReportedTwiceIsAnInternalError) {
  EXPECT_DEATH(
      {
        Metrics m(ThreeNames());
        m.Add("rms_front_accel_g", 0.05);
        m.Add("rms_front_accel_g", 0.06);
      },
      "metric reported twice");
  EXPECT_DEATH(Metrics::MakeNameList({"a_g", "b_g", "a_g"}), "listed twice: a_g");
}

// The names a case, its CSV row and the case database carry: a contract, so
// spelled out here in the enum's order; each recorded name reads back.
TEST(EvaluationStatusTest, NamesAreTheRecordedWordsAndReadBack) {
  std::string names;
  for (const EvaluationStatus status :
       {EvaluationStatus::kOk, EvaluationStatus::kUnstable, EvaluationStatus::kIntegratorFailure,
        EvaluationStatus::kNonFinite, EvaluationStatus::kInfeasibleDesign,
        EvaluationStatus::kNotConverged, EvaluationStatus::kTimeout,
        EvaluationStatus::kNotEvaluated}) {
    names += std::string(names.empty() ? "" : " ") + ToString(status);
    EXPECT_EQ(ParseEvaluationStatus(ToString(status)), status);
  }
  EXPECT_EQ(names,
            "ok unstable integrator-failure non-finite infeasible-design not-converged timeout "
            "not-evaluated");
  EXPECT_EQ(ParseEvaluationStatus("failed"), std::nullopt);
}

}  // namespace
}  // namespace railopt
