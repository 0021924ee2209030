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

TEST(MetricsTest, AnAbsentMetricKeepsItsSlotAsNaNAndIsNoNonFiniteValue) {
  Metrics m(ThreeNames());
  m.Add("rms_front_accel_g", 0.05);
  m.AddAbsent("rms_rear_stroke_in");
  m.Add("power_kw", 1.0);
  EXPECT_TRUE(m.shares_names());  // the slot follows the declared list
  ASSERT_NE(m.Find("rms_rear_stroke_in"), nullptr);
  EXPECT_TRUE(std::isnan(m.Get("rms_rear_stroke_in")));
  EXPECT_TRUE(Metrics::IsAbsent(m.value(1)));
  EXPECT_FALSE(Metrics::IsAbsent(m.value(0)));
  std::string bad = "unchanged";
  EXPECT_TRUE(m.AllFinite(&bad));
  EXPECT_EQ(bad, "unchanged");
}

TEST(MetricsTest, AComputedNaNAfterAnAbsentMetricStillFails) {
  Metrics m(ThreeNames());
  m.AddAbsent("rms_front_accel_g");
  m.Add("rms_rear_stroke_in", std::numeric_limits<double>::quiet_NaN());
  m.Add("power_kw", std::numeric_limits<double>::infinity());
  std::string bad;
  EXPECT_FALSE(m.AllFinite(&bad));
  EXPECT_EQ(bad, "rms_rear_stroke_in");  // the first computed one, not the absent one
  Metrics copy = m;                      // the verdict travels with the values
  EXPECT_FALSE(copy.AllFinite(nullptr));
}

TEST(MetricsTest, ARecordedNaNReadsBackAsAbsent) {
  Metrics m;
  m.AddRecorded("critical_speed_mph", std::numeric_limits<double>::quiet_NaN());
  m.AddRecorded("rms_front_accel_g", 0.05);
  m.AddRecorded("avg_flow_lbm_s", 0.0);  // an old database's 0 stays a number
  EXPECT_TRUE(m.AllFinite(nullptr));
  EXPECT_TRUE(Metrics::IsAbsent(m.Get("critical_speed_mph")));
  EXPECT_EQ(m.Get("avg_flow_lbm_s"), 0.0);
}

// A model computing "b_g" only when flag "compute_b" is set.
class FlaggedModel final : public Model {
 public:
  FlaggedModel() { schema_.Add(ParameterSpec::Flag("compute_b", false, "compute b_g")); }
  std::string_view name() const override { return "flagged"; }
  std::string_view description() const override { return "test"; }
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::vector<std::string> metric_names() const override { return {"a_g", "b_g"}; }
  bool ComputesMetric(const ParameterSet& p, std::string_view metric,
                      MetricRequirement* needed) const override {
    if (metric != "b_g" || p.Flag("compute_b")) return true;
    if (needed) *needed = {"compute_b", "compute_b = true"};
    return false;
  }
  Evaluation Evaluate(const ParameterSet&, const EvaluationOptions&) const override { return {}; }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<FlaggedModel>(); }

 private:
  ParameterSchema schema_;
};

TEST(ModelTest, EveryDeclaredMetricIsComputedByDefault) {
  class Plain final : public Model {
   public:
    std::string_view name() const override { return "plain"; }
    std::string_view description() const override { return "test"; }
    const ParameterSchema& schema() const override { return schema_; }
    ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
    std::vector<std::string> metric_names() const override { return {"a_g"}; }
    Evaluation Evaluate(const ParameterSet&, const EvaluationOptions&) const override { return {}; }
    std::unique_ptr<Model> Clone() const override { return std::make_unique<Plain>(); }

   private:
    ParameterSchema schema_;
  } plain;
  const ParameterSet parameters(&plain.schema());
  EXPECT_TRUE(plain.ComputesMetric(parameters, "a_g", nullptr));
  EXPECT_NO_THROW(RequireComputedMetric(plain, parameters, "a_g", "objective", {}, "metric"));
}

TEST(ModelTest, ANotComputedMetricIsRefusedNamingItAndTheKeyThatComputesIt) {
  const FlaggedModel model;
  ParameterSet parameters(&model.schema());
  EXPECT_NO_THROW(RequireComputedMetric(model, parameters, "a_g", "objective", {}, "metric"));
  try {
    RequireComputedMetric(model, parameters, "b_g", "constraint", SourceLocation{"study.toml", 7},
                          "metric", "scenario 'x'");
    FAIL() << "no UserError";
  } catch (const UserError& error) {
    EXPECT_EQ(error.key(), "metric");
    EXPECT_EQ(error.where().line, 7);
    EXPECT_EQ(error.message(),
              "constraint `b_g` (scenario 'x') is not computed by this configuration: set "
              "compute_b = true");
  }
  parameters.Set("compute_b", true, SourceLocation{"study.toml", 2});
  EXPECT_NO_THROW(RequireComputedMetric(model, parameters, "b_g", "constraint", {}, "metric"));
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
