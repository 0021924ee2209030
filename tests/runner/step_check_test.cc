// [step_check]: the sampled designs at dt and dt/2, the error bound that stops
// a study whose step is too coarse for its box, and the input errors.
#include <gtest/gtest.h>

#include <string>

#include "test_files.h"
#include <railopt/runner/design/step_check.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::TempDir;

// Section 5.5's cylinder with a 2.5 in^3 dead volume, sampled RK4: at kf =
// 0.003 in^2/lb the loop is stiff and a 1 ms step misjudges the supply flow by
// more than 10 % (docs/pneumatic.md), while kf = 5e-5 is benign.
std::string PneumaticStudy(double dt, double kf_upper, const std::string& check) {
  return std::string(R"([study]
kind = "pareto"
model = ")") +
         RAILOPT_SOURCE_DIR +
         R"(/studies/airmass.toml"
set = { "sim.integrator" = "dysys-rk4", "sim.dt" = )" +
         std::to_string(dt) + R"(, "actuator.kind" = "cylinder", "actuator.dead_volume" = 2.5 }
[[variables]]
key = "actuator.kf"
lower = 0.00005
upper = )" +
         std::to_string(kf_upper) +
         R"(
scale = "log"
[objectives]
metrics = ["rms_accel_g", "avg_flow_lbm_s"]
reference_point = [0.06, 0.3]
[optimizer]
method = "nsga2"
population = 8
max_evaluations = 16
seed = 1
)" + check;
}

constexpr const char* kCheck = R"(
[step_check]
key = "sim.dt"
max_error_pct = 2.0
)";

TEST(StepCheck, DesignsAreTheCornersAndTheCentre) {
  EXPECT_EQ(StepCheckDesigns(1).size(), 3u);
  EXPECT_EQ(StepCheckDesigns(3).size(), 9u);
  EXPECT_EQ(StepCheckDesigns(6).size(), 65u);
  EXPECT_EQ(StepCheckDesigns(8).size(), 17u);  // axis ends: 2^8 corners would be too many
  EXPECT_EQ(StepCheckDesigns(2).back(), (std::vector<double>{0.5, 0.5}));
}

TEST(StepCheck, ACoarseStepInAStiffCornerStopsTheStudyNamingTheDesign) {
  TempDir dir;
  const auto path = dir.Write("coarse.toml", PneumaticStudy(0.001, 0.003, kCheck));
  const std::string error = testing::StudyErrorOf(path);
  EXPECT_NE(error.find("step_check"), std::string::npos) << error;
  EXPECT_NE(error.find(" changes by "), std::string::npos) << error;
  EXPECT_NE(error.find("actuator.kf = 0.003"), std::string::npos) << error;
}

TEST(StepCheck, TheSameStepPassesOnABenignBoxAndIsReported) {
  TempDir dir;
  const auto path = dir.Write("benign.toml", PneumaticStudy(0.001, 0.0001, kCheck));
  const auto result = RunStudy(path, {});
  const auto check = ToJson(result)["summary"]["step_check"];
  ASSERT_TRUE(check.is_object()) << ToJson(result)["summary"].dump();
  EXPECT_TRUE(check["passed"].get<bool>());
  EXPECT_EQ(check["designs"], 3);
  EXPECT_LE(check["worst_error_pct"].get<double>(), 2.0);
  EXPECT_EQ(check["rows"].size(), 6u);  // 3 designs x the two objectives
}

TEST(StepCheck, BadInputNamesTheKey) {
  TempDir dir;
  auto error_of = [&](const std::string& name, const std::string& check) {
    return testing::StudyErrorOf(dir.Write(name, PneumaticStudy(0.001, 0.0001, check)));
  };
  EXPECT_NE(error_of("a.toml", "[step_check]\nkey = \"sim.steps\"\nmax_error_pct = 1\n")
                .find("step_check.key"),
            std::string::npos);
  EXPECT_NE(error_of("b.toml", "[step_check]\nkey = \"sim.dt\"\nmax_error_pct = 0\n")
                .find("step_check.max_error_pct"),
            std::string::npos);
  EXPECT_NE(
      error_of("c.toml", "[step_check]\nkey = \"sim.dt\"\nmax_error_pct = 1\nmetrics = [\"x\"]\n")
          .find("has no metric 'x'"),
      std::string::npos);
  EXPECT_NE(error_of("d.toml", "[step_check]\nkey = \"sim.dt\"\nmax_error_pct = 1\nsize = 3\n")
                .find("step_check.size"),
            std::string::npos);
}

}  // namespace
}  // namespace railopt::runner
