#include "runner/design_study.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runner/output.h"
#include "test_files.h"

namespace railopt::runner {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::TempDir;
using railopt::testing::WriteOscillatorStudy;

const char* kOptimizeStudy = R"([study]
kind = "optimize"
model = "osc.toml"
set = { "oscillator.stiffness" = 2500.0 }
[[variables]]
key = "oscillator.damping"
lower = -100.0
upper = 2000.0
scale = "linear"
[objective]
terms = [{ metric = "rms_velocity_in_s", weight = 1.0, scale = 0.1 }]
[[constraints]]
metric = "damping_ratio"
max = 0.2
[optimizer]
algorithm = "nlopt:LN_COBYLA"
starts = 4
seed = 1
max_evaluations = 800
)";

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

}  // namespace
}  // namespace railopt::runner
