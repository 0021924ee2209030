// [verify] of optimize and pareto studies: the designs a search found,
// evaluated on a second model study, against direct evaluations of that model;
// bad [verify] sections; resume; the report.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/analytic/oscillator_model.h>
#include <railopt/model/model_registry.h>
#include <railopt/runner/design/verification.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>

namespace railopt {
namespace {

using runner::RunOptions;
using runner::RunStudy;
using runner::StudyResult;
using runner::VerifiedDesign;
using testing::OscillatorOptimize;
using testing::OscillatorPareto;
using testing::TempDir;
using testing::WriteOscillatorStudy;

// The oscillator heavier and stiffer: the search's stiffness (its [study] set)
// must reach it, the mass must not come from the search model.
constexpr const char* kHeavyOscillator = R"([study]
model = "oscillator"
[oscillator]
mass = 1500.0
stiffness = 9999.0
)";

// An oscillator without the excitation key (a fixed force PSD), with a key of
// its own, that fails above a damping: a verify model sharing most keys.
class FragileOscillator final : public Model {
 public:
  FragileOscillator() {
    for (const auto& spec : oscillator_.schema().specs()) {
      if (spec.key != "excitation.force_psd") schema_.Add(spec);
    }
    schema_.Add(ParameterSpec::Real("fragile.fail_above", "lb-s/in", 1.0e9, "c_max",
                                    "damping above which the evaluation fails"));
  }
  std::string_view name() const override { return "oscillator-fragile"; }
  std::string_view description() const override { return "test verify model"; }
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::vector<std::string> metric_names() const override { return oscillator_.metric_names(); }
  Evaluation Evaluate(const ParameterSet& p, const EvaluationOptions& options) const override {
    if (p.Real("oscillator.damping") > p.Real("fragile.fail_above")) {
      return Evaluation::Failure(EvaluationStatus::kIntegratorFailure,
                                 "damping above fragile.fail_above");
    }
    ParameterSet inner(&oscillator_.schema());
    for (const auto& spec : schema_.specs()) {
      if (oscillator_.schema().Find(spec.key)) inner.Set(spec.key, p.Value(spec.key), {});
    }
    return oscillator_.Evaluate(inner, options);
  }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<FragileOscillator>(); }

 private:
  analytic::OscillatorModel oscillator_;
  ParameterSchema schema_;
};

void RegisterFragileOscillator() {
  static const bool registered = [] {
    RegisterModel("oscillator-fragile", [] { return std::make_unique<FragileOscillator>(); });
    return true;
  }();
  (void)registered;
}

// Quiet, recorded in DIR/out.
RunOptions RecordedIn(const TempDir& dir) {
  RunOptions options;
  options.out_dir = dir.path() + "/out";
  options.show_progress = false;
  return options;
}

std::string VerifySection(const std::string& model, const std::string& designs) {
  return "[verify]\nmodel = \"" + model + "\"\ndesigns = \"" + designs + "\"\n";
}

// The verify model study evaluated directly at a verified design, with the
// search study's stiffness.
Evaluation DirectEvaluation(const std::string& model_file, const VerifiedDesign& d,
                            double stiffness) {
  std::vector<runner::Assignment> set = {{"oscillator.stiffness", stiffness, {}}};
  for (const auto& [key, value] : d.inputs) set.push_back({key, value, {}});
  return runner::EvaluateCase("direct", runner::Resolve(runner::LoadModelStudy(model_file), set),
                              RunOptions{})
      .evaluation;
}

void ExpectSameMetrics(const Metrics& expected, const Metrics& actual, const std::string& what) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  for (const auto& [name, value] : expected.items()) {
    ASSERT_NE(actual.Find(name), nullptr) << what << " " << name;
    EXPECT_DOUBLE_EQ(*actual.Find(name), value) << what << " " << name;
  }
}

// The case of `result` named `name`, or nullptr.
const runner::CaseResult* FindCase(const StudyResult& result, const std::string& name) {
  for (const auto& c : result.cases) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// The name of the i-th front case of a pareto study.
std::string FrontName(size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "front-%03zu", i);
  return name;
}

double InputOf(const runner::CaseResult& c, const std::string& key) {
  for (const auto& [k, v] : c.inputs) {
    if (k == key) return std::get<double>(v);
  }
  return std::nan("");
}

// Each verified design sits at the front case `case_name` and its verify
// metrics are the verify model's own at that design.
void ExpectVerifiedAt(const StudyResult& result, const VerifiedDesign& d,
                      const std::string& case_name, const std::string& verify_file,
                      double stiffness) {
  const runner::CaseResult* c = FindCase(result, case_name);
  ASSERT_NE(c, nullptr) << case_name;
  for (const auto& [key, value] : d.inputs) EXPECT_EQ(value, InputOf(*c, key)) << d.role << key;
  ExpectSameMetrics(c->evaluation.metrics, d.search, d.role + " search");
  const Evaluation direct = DirectEvaluation(verify_file, d, stiffness);
  ASSERT_TRUE(direct.ok());
  ExpectSameMetrics(direct.metrics, d.verify.metrics, d.role + " verify");
}

TEST(VerifyStudy, OptimizeVerifiesItsOptimumOnTheSecondModel) {
  TempDir dir;
  const std::string heavy = dir.Write("heavy.toml", kHeavyOscillator);
  const std::string path = WriteOscillatorStudy(
      dir, "opt.toml", OscillatorOptimize("", 10.0, 2, 300) + VerifySection("heavy.toml", "best"));
  RunOptions options = RecordedIn(dir);
  const StudyResult result = RunStudy(path, options);
  ASSERT_TRUE(VerificationOf(result));
  const auto& v = *VerificationOf(result);
  EXPECT_EQ(v.search_model, "oscillator");
  EXPECT_EQ(v.verify_model, "oscillator");
  EXPECT_EQ(v.evaluated, 1);
  EXPECT_EQ(v.failed, 0);
  ASSERT_EQ(v.verified.size(), 1u);
  const VerifiedDesign& best = v.verified[0];
  EXPECT_EQ(best.role, "best");
  ExpectVerifiedAt(result, best, "best", heavy, 2500.0);
  // The mass is the verify model's: sqrt(1200 / 1500) of the search's frequency.
  const nlohmann::json document = runner::ToJson(result);
  const double difference =
      document["verification"]["verified"][0]["relative_difference"]["natural_frequency_hz"];
  EXPECT_NEAR(difference, std::sqrt(1200.0 / 1500.0) - 1.0, 1e-12);
  EXPECT_NE(runner::HumanReport(result).find("verification: designs \"best\""), std::string::npos);
  // The report shows the verification from what is in the folder.
  runner::WriteOutputs(result, options.out_dir, "test");
  const std::string html = runner::ReportHtml(options.out_dir, runner::ReportOptions{});
  EXPECT_NE(html.find("id=\"verification\""), std::string::npos);
  EXPECT_NE(html.find("heavy.toml"), std::string::npos);
}

TEST(VerifyStudy, ParetoVerifiesEachObjectivesBestTheKneeOrTheWholeFront) {
  TempDir dir;
  const std::string heavy = dir.Write("heavy.toml", kHeavyOscillator);
  RunOptions options;
  options.show_progress = false;
  auto run = [&](const std::string& designs) {
    const std::string path = WriteOscillatorStudy(
        dir, designs + ".toml",
        OscillatorPareto("nsga2", "", "") + VerifySection("heavy.toml", designs));
    return RunStudy(path, options);
  };
  // Stiffness is a design variable here; the study sets none.
  const auto stiffness_of = [](const VerifiedDesign& d) { return d.inputs[0].second; };

  const StudyResult best = run("best");
  ASSERT_TRUE(VerificationOf(best));
  size_t front_size = 0;
  while (FindCase(best, FrontName(front_size))) ++front_size;
  ASSERT_GE(front_size, 3u);
  const auto& extremes = VerificationOf(best)->verified;
  ASSERT_EQ(extremes.size(), 2u);
  EXPECT_EQ(extremes[0].role, "best rms_displacement_in");
  EXPECT_EQ(extremes[1].role, "best natural_frequency_hz");
  ExpectVerifiedAt(best, extremes[0], FrontName(0), heavy, stiffness_of(extremes[0]));
  ExpectVerifiedAt(best, extremes[1], FrontName(front_size - 1), heavy, stiffness_of(extremes[1]));

  // The knee: the least sum of objectives normalized over the front.
  const StudyResult knee = run("knee");
  ASSERT_TRUE(VerificationOf(knee));
  ASSERT_EQ(VerificationOf(knee)->verified.size(), 1u);
  const auto objective = [&](size_t i, const char* metric) {
    return FindCase(knee, FrontName(i))->evaluation.metrics.Get(metric);
  };
  std::string knee_case;
  double least = 1e300;
  for (size_t i = 0; i < front_size; ++i) {
    double sum = 0.0;
    for (const char* metric : {"rms_displacement_in", "natural_frequency_hz"}) {
      const double a = objective(0, metric), b = objective(front_size - 1, metric);
      sum += (objective(i, metric) - std::min(a, b)) / std::fabs(b - a);
    }
    if (sum < least) least = sum, knee_case = FrontName(i);
  }
  const VerifiedDesign& k = VerificationOf(knee)->verified[0];
  EXPECT_EQ(k.role, "knee");
  ExpectVerifiedAt(knee, k, knee_case, heavy, stiffness_of(k));

  const StudyResult front = run("front");
  ASSERT_TRUE(VerificationOf(front));
  ASSERT_EQ(VerificationOf(front)->verified.size(), front_size);
  for (const auto& d : VerificationOf(front)->verified)
    ExpectVerifiedAt(front, d, d.role, heavy, stiffness_of(d));
}

TEST(VerifyStudy, AFailedVerifyEvaluationIsAFailedPointAndUnknownSetKeysAreSkipped) {
  RegisterFragileOscillator();
  TempDir dir;
  dir.Write("fragile.toml",
            "[study]\nmodel = \"oscillator-fragile\"\n[fragile]\nfail_above = 150.0\n");
  std::string study = OscillatorOptimize("", 10.0, 1, 200) + VerifySection("fragile.toml", "best");
  const std::string set = "set = { \"oscillator.stiffness\" = 2500.0 }";
  study.replace(study.find(set), set.size(),
                "set = { \"oscillator.stiffness\" = 2500.0, \"excitation.force_psd\" = 2.0e4 }");
  const std::string path = WriteOscillatorStudy(dir, "opt.toml", study);
  RunOptions options = RecordedIn(dir);
  const StudyResult result = RunStudy(path, options);
  ASSERT_TRUE(VerificationOf(result));
  const auto& v = *VerificationOf(result);
  EXPECT_EQ(v.skipped_keys, std::vector<std::string>{"excitation.force_psd"});
  ASSERT_EQ(v.verified.size(), 1u);
  EXPECT_GT(v.verified[0].inputs[0].second, 150.0);  // the optimum damping is about 200
  EXPECT_EQ(v.verified[0].verify.status, EvaluationStatus::kIntegratorFailure);
  EXPECT_EQ(v.verified[0].verify.reason, "damping above fragile.fail_above");
  EXPECT_EQ(v.failed, 1);
  EXPECT_EQ(runner::StudyExitCode(result, false), runner::kExitSuccess);
  const nlohmann::json json = runner::ToJson(result)["verification"]["verified"][0];
  EXPECT_EQ(json["verify_status"], "integrator-failure");
  EXPECT_EQ(json["verify_reason"], "damping above fragile.fail_above");
  runner::WriteOutputs(result, options.out_dir, "test");
  const std::string html = runner::ReportHtml(options.out_dir, runner::ReportOptions{});
  EXPECT_NE(html.find("damping above fragile.fail_above"), std::string::npos);
  EXPECT_NE(html.find("excitation.force_psd"), std::string::npos);
}

TEST(VerifyStudy, BadVerifySectionsAreUserErrorsNamingTheFileAndKey) {
  RegisterFragileOscillator();
  TempDir dir;
  dir.Write("heavy.toml", kHeavyOscillator);
  dir.Write("fragile.toml", "[study]\nmodel = \"oscillator-fragile\"\n");
  const std::string optimize = OscillatorOptimize("", 10.0, 1, 50);
  std::string psd_variable = optimize;
  psd_variable.insert(psd_variable.find("[objective]"),
                      "[[variables]]\nkey = \"excitation.force_psd\"\nlower = 1.0\nupper = 2.0\n");
  const struct {
    std::string study, key, message;
  } cases[] = {
      {optimize + VerifySection("heavy.toml", "all"), "verify.designs", "got \"all\""},
      {optimize + VerifySection("heavy.toml", "knee"), "verify.designs", "Pareto front"},
      {optimize + VerifySection("missing.toml", "best"), "verify.model", "missing.toml"},
      {optimize + "[verify]\nmodel = \"heavy.toml\"\nwhich = \"best\"\n", "verify.which",
       "unknown"},
      {testing::OscillatorGridSweep(2, 2) + VerifySection("heavy.toml", "best"), "verify",
       "optimize or pareto"},
      {psd_variable + VerifySection("fragile.toml", "best"), "verify.model",
       "fragile.toml (model oscillator-fragile) has no key 'excitation.force_psd'"},
  };
  for (const auto& c : cases) {
    const std::string path = WriteOscillatorStudy(dir, "bad.toml", c.study);
    try {
      RunStudy(path, RunOptions{});
      ADD_FAILURE() << "no error for " << c.key;
    } catch (const UserError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find("bad.toml"), std::string::npos) << what;
      EXPECT_NE(what.find("key '" + c.key + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

// A resumed study replays its search from the record; the verification it
// recorded is taken from there, one it lost is evaluated again.
TEST(VerifyStudy, ResumeRedoesNeitherTheSearchNorARecordedVerification) {
  TempDir dir;
  dir.Write("heavy.toml", kHeavyOscillator);
  const std::string path = WriteOscillatorStudy(
      dir, "opt.toml", OscillatorOptimize("", 10.0, 2, 300) + VerifySection("heavy.toml", "best"));
  RunOptions options = RecordedIn(dir);
  const nlohmann::json first = runner::ToJson(RunStudy(path, options));
  options.resume = true;
  auto resume = [&] {
    const nlohmann::json resumed = runner::ToJson(RunStudy(path, options));
    EXPECT_EQ(resumed["summary"]["replayed_evaluations"], first["summary"]["evaluations"]);
    EXPECT_EQ(resumed["verification"]["verified"], first["verification"]["verified"]);
    return resumed["verification"];
  };
  const nlohmann::json recorded = resume();
  EXPECT_EQ(recorded["evaluated"], 0);
  EXPECT_EQ(recorded["replayed"], 1);
  // A study killed during its verification has recorded none.
  runner::CaseRecorder::OpenForResume(options.out_dir)->SetState("verification", "{}");
  const nlohmann::json redone = resume();
  EXPECT_EQ(redone["evaluated"], 1);
  EXPECT_EQ(redone["replayed"], 0);
}

}  // namespace
}  // namespace railopt
