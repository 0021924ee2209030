#include <railopt/runner/design/design_study.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "test_files.h"
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::TempDir;
using railopt::testing::WriteOscillatorStudy;

const std::string kOptimizeStudy = railopt::testing::OscillatorOptimize("", -100.0, 4, 800);

TEST(OptimizeStudy, BestFeasibleDesignIsTheFirstCaseWithASummary) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "opt.toml", kOptimizeStudy);
  RunOptions options;
  options.threads = 2;
  const auto result = RunStudy(path, options);
  ASSERT_TRUE(result.success());
  const auto json = ToJson(result);
  const auto& best = json["cases"][0];
  EXPECT_EQ(best["name"], "best");
  // c* = 0.2 * 2 sqrt(k m) with m = 1200 slug = 100 lbf-s^2/in: 200 lb-s/in.
  EXPECT_NEAR(best["inputs"]["oscillator.damping"].get<double>(), 200.0, 0.05);
  EXPECT_TRUE(best["metrics"].contains("rms_displacement_in")) << "every metric of the model";
  EXPECT_TRUE(json["summary"].contains("evaluations"));
  EXPECT_TRUE(json["summary"].contains("wall_time_s"));
  EXPECT_EQ(json["summary"]["termination"], "converged");
  EXPECT_LE(json["summary"]["constraint_violation"].get<double>(), 1e-6);
  EXPECT_GT(json["summary"]["failed_evaluations"].get<int>(), 0) << "c <= 0 points are unstable";
}

TEST(OptimizeStudy, UnknownVariableKeyIsRejectedBeforeTheFirstEvaluation) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  std::string text = kOptimizeStudy;
  text.replace(text.find("key = \"oscillator.damping\""), 26, "key = \"oscillator.dampin\"");
  const auto path = dir.Write("opt.toml", text);
  try {
    RunStudy(path, {});
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("oscillator.dampin"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find(":6:"), std::string::npos) << error.what();
  }
}

TEST(OptimizeStudy, UnknownAlgorithmAndUnknownMetricAreUserErrors) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  std::string text = kOptimizeStudy;
  text.replace(text.find("LN_COBYLA"), 9, "LN_NOSUCH");
  EXPECT_THROW(RunStudy(dir.Write("a.toml", text), {}), UserError);
  text = kOptimizeStudy;
  text.replace(text.find("metric = \"damping_ratio\""), 24, "metric = \"damping_rati\"");
  EXPECT_THROW(RunStudy(dir.Write("b.toml", text), {}), UserError);
}

TEST(SweepStudy, TooManyPointsAreRefusedWhenParsed) {
  TempDir dir;
  const std::string grid = R"([study]
kind = "sweep"
model = "osc.toml"
[[variables]]
key = "oscillator.damping"
lower = 10.0
upper = 400.0
levels = 1000
[[variables]]
key = "oscillator.stiffness"
lower = 1000.0
upper = 4000.0
levels = 2000000000
)";
  try {
    ParseStudy(ReadStudySource(WriteOscillatorStudy(dir, "grid.toml", grid)), {});
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.key(), "variables.levels");
    EXPECT_EQ(e.where().line, 10) << e.what();
    EXPECT_NE(std::string(e.what()).find("oscillator.stiffness"), std::string::npos) << e.what();
  }
  const std::string lhs = R"([study]
kind = "sweep"
model = "osc.toml"
[[variables]]
key = "oscillator.damping"
lower = 10.0
upper = 400.0
[sweep]
method = "lhs"
samples = 9000000000000
)";
  try {
    ParseStudy(ReadStudySource(dir.Write("lhs.toml", lhs)), {});
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.key(), "sweep.samples");
  }
}

TEST(SweepStudy, GridAndLatinHypercubeReportEveryCase) {
  TempDir dir;
  const auto grid = WriteOscillatorStudy(dir, "grid.toml", R"([study]
kind = "sweep"
model = "osc.toml"
[[variables]]
key = "oscillator.damping"
lower = -100.0
upper = 400.0
levels = 6
[[variables]]
key = "oscillator.stiffness"
lower = 1000.0
upper = 4000.0
levels = 3
[sweep]
method = "grid"
)");
  const auto result = RunStudy(grid, {});
  ASSERT_EQ(result.cases.size(), 18u);
  EXPECT_FALSE(result.cases[0].evaluation.ok()) << "c = -100 is an unstable point, reported";
  EXPECT_TRUE(result.success()) << "failed points are results of a sweep";
  std::string text = R"([study]
kind = "sweep"
model = "osc.toml"
[[variables]]
key = "oscillator.damping"
lower = 10.0
upper = 400.0
scale = "log"
[sweep]
method = "lhs"
samples = 25
seed = 3
)";
  const auto lhs = RunStudy(dir.Write("lhs.toml", text), {});
  EXPECT_EQ(lhs.cases.size(), 25u);
  RunOptions one_thread;
  one_thread.threads = 1;
  const auto again = RunStudy(dir.Write("lhs.toml", text), one_thread);
  for (size_t i = 0; i < 25; ++i) {
    EXPECT_EQ(lhs.cases[i].evaluation.metrics.Get("rms_displacement_in"),
              again.cases[i].evaluation.metrics.Get("rms_displacement_in"));
  }
}

const std::string kParetoStudy = railopt::testing::OscillatorPareto("METHOD", "", "levels = 4\n");

const std::string kStoppedSweep = railopt::testing::OscillatorGridSweep(30, 5);

// Cases whose design the study skipped on its stop request.
int SkippedCases(const StudyResult& result) {
  int skipped = 0;
  for (const auto& c : result.cases) skipped += c.evaluation.reason == "study stopped" ? 1 : 0;
  return skipped;
}

// A wall-time budget spent before the first evaluation, or during the run:
// every study kind stops through the drivers' stop request, records only what
// it evaluated, reports the budget as its termination, and a resume without
// the budget gives the uninterrupted result.
TEST(StoppedStudy, EveryKindStopsOnItsBudgetAndResumesToTheSameResult) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  std::string nsga2 = kParetoStudy, epsilon = kParetoStudy;
  nsga2.replace(nsga2.find("METHOD"), 6, "nsga2");
  epsilon.replace(epsilon.find("METHOD"), 6, "epsilon");
  const std::vector<std::pair<std::string, std::string>> studies = {{"optimize", kOptimizeStudy},
                                                                    {"sweep", kStoppedSweep},
                                                                    {"nsga2", nsga2},
                                                                    {"epsilon", epsilon}};
  for (const auto& [name, text] : studies) {
    const auto path = dir.Write(name + ".toml", text);
    RunOptions options;
    options.threads = 2;
    options.show_progress = false;
    const auto reference = ToJson(RunStudy(path, options));
    for (const double budget : {1e-9, 0.002}) {
      options.out_dir = dir.path() + "/" + name + (budget < 1e-6 ? "-at-once" : "-during");
      options.max_wall_time_s = budget;
      options.resume = false;
      const auto stopped = RunStudy(path, options);
      const auto json = ToJson(stopped);
      const long recorded = CaseReader::Open(options.out_dir)->Count();
      EXPECT_EQ(json["summary"]["recorder"]["cases"], recorded) << name;
      if (budget < 1e-6) {
        EXPECT_EQ(recorded, 0) << name << ": nothing evaluated, nothing recorded";
      }
      if (name == "sweep") {
        EXPECT_EQ(static_cast<long>(stopped.cases.size()) - SkippedCases(stopped), recorded)
            << "skipped points are reported, not recorded";
      } else if (budget < 1e-6) {
        EXPECT_EQ(json["summary"]["termination"], "wall-time-budget") << name;
      }
      options.max_wall_time_s = 0.0;
      options.resume = true;
      const auto resumed = ToJson(RunStudy(path, options));
      // A design asked for twice is recorded once and replayed twice.
      EXPECT_GE(resumed["summary"]["replayed_evaluations"].get<long>(), recorded) << name;
      EXPECT_EQ(resumed["cases"].size(), reference["cases"].size()) << name;
      for (size_t i = 0; i < reference["cases"].size() && i < resumed["cases"].size(); ++i) {
        EXPECT_EQ(resumed["cases"][i]["inputs"], reference["cases"][i]["inputs"]) << name << i;
        EXPECT_EQ(resumed["cases"][i]["metrics"], reference["cases"][i]["metrics"]) << name << i;
      }
      EXPECT_EQ(resumed["summary"]["evaluations"], reference["summary"]["evaluations"]) << name;
    }
  }
}

}  // namespace
}  // namespace railopt::runner
