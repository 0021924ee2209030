// [verify] on the time-domain car (model vehicle-time, short records): a
// design whose cylinder runs out of travel fails with the model's own reason,
// and the paired reference run sees the same track seeds.
#include <gtest/gtest.h>

#include <string>

#include "test_files.h"
#include <railopt/runner/design/verification.h>
#include <railopt/runner/study/run.h>

namespace railopt {
namespace {

using runner::RunOptions;
using runner::RunStudy;
using testing::TempDir;

const std::string kStudies = std::string(RAILOPT_SOURCE_DIR) + "/studies/";

// A pareto study of the frequency-domain car's local gains, one NSGA-II
// generation of 8, verified on `verify_model`; `set` joins [study] set.
std::string CarStudy(const TempDir& dir, const std::string& set, const std::string& verify) {
  return dir.Write("car.toml", R"([study]
kind = "pareto"
model = ")" + kStudies + R"(vehicle.toml"
set = { "control.law" = "local", "solver.compute_critical_speed" = false)" +
                                   set + R"( }
[[variables]]
key = "control.cv"
lower = 3000.0
upper = 20000.0
[[variables]]
key = "control.ca"
lower = 100.0
upper = 1000.0
[objectives]
metrics = ["iso2631_wd_rms_front_m_s2", "rms_front_stroke_in"]
[optimizer]
method = "nsga2"
population = 8
max_evaluations = 8
seed = 1
[verify]
)" + verify);
}

// vehicle-time.toml with records of `duration_s` and `extra` lines.
std::string TimeModel(const TempDir& dir, double duration_s, const std::string& extra) {
  return dir.Write("time.toml", "[study]\nmodel = \"vehicle-time\"\ninclude = [\"" + kStudies +
                                    "vehicle-time.toml\"]\n[sim]\nduration = " +
                                    std::to_string(duration_s) + "\n" + extra);
}

RunOptions QuietOnTwoThreads() {
  RunOptions options;
  options.show_progress = false;
  options.threads = 2;
  return options;
}

TEST(VerifyVehicle, ACylinderOutOfTravelFailsWithTheModelsReason) {
  TempDir dir;
  // Section 5.5's 25 in^2 cylinder reaches its end stop at 1.5 in of stroke
  // (with 1 in^3 of dead volume a chamber would empty at 1.54 in); twice the
  // class 6 PSD drives it there within seconds. Without
  // bump stops the frequency-domain car does not ask its travel to reach
  // past their compression, so the search keeps such designs.
  TimeModel(dir, 15.0, "");
  const std::string path = CarStudy(
      dir,
      R"(, "actuator.dynamics" = "pneumatic", "actuator.kind" = "cylinder", "actuator.cylinder_area" = 25.0, "actuator.dead_volume" = 1.0, "actuator.line_volume_in3" = 0.0, "bumpstop.stiffness" = 0.0, "valve.bandwidth_hz" = 30.0, "track.scale" = 2.0)",
      "model = \"time.toml\"\ndesigns = \"every-3rd\"\npaired_seeds = true\nduration_min = 0.3\n");
  const runner::StudyResult result = RunStudy(path, QuietOnTwoThreads());
  ASSERT_TRUE(VerificationOf(result));
  const auto& v = *VerificationOf(result);
  EXPECT_EQ(v.realizations, 2) << "0.3 min over records of 10 s of statistics";
  ASSERT_FALSE(v.verified.empty());
  int out_of_travel = 0;
  for (const auto& d : v.verified) {
    if (d.verify.ok()) continue;
    ++out_of_travel;
    EXPECT_FALSE(d.passed);
    EXPECT_EQ(d.verify.status, EvaluationStatus::kInfeasibleDesign) << d.verify.reason;
    EXPECT_EQ(d.failures, std::vector<std::string>{"evaluation"});
    const bool travel = d.verify.reason.find("leaves no chamber volume") != std::string::npos ||
                        d.verify.reason.find("end stop") != std::string::npos ||
                        d.verify.reason.find("chamber pressure not positive") != std::string::npos;
    EXPECT_TRUE(travel) << d.verify.reason;
    EXPECT_NE(d.failure_reason.find(d.verify.reason), std::string::npos) << d.failure_reason;
    EXPECT_NE(d.failure_reason.find("infeasible-design"), std::string::npos);
  }
  EXPECT_GT(out_of_travel, 0);
}

TEST(VerifyVehicle, ThePairedRunSeesTheSameTrackSeeds) {
  TempDir dir;
  // The verify model's own actuator is the ideal one: the paired reference is
  // then the same run, and only the same seeds give the same numbers.
  TimeModel(dir, 10.0, "[actuator]\ndynamics = \"ideal\"\n");
  const std::string path = CarStudy(dir, "", R"(model = "time.toml"
designs = "every-4th"
paired_seeds = true
duration_min = 0.25
)");
  const runner::StudyResult result = RunStudy(path, QuietOnTwoThreads());
  ASSERT_TRUE(VerificationOf(result));
  ASSERT_FALSE(VerificationOf(result)->verified.empty());
  EXPECT_EQ(VerificationOf(result)->realizations, 3);
  for (const auto& d : VerificationOf(result)->verified) {
    ASSERT_TRUE(d.verify.ok()) << d.verify.reason;
    ASSERT_TRUE(d.paired);
    ASSERT_EQ(d.paired_verify.metrics.size(), d.verify.metrics.size());
    for (const auto& [name, value] : d.verify.metrics.items()) {
      if (Metrics::IsAbsent(value)) {  // an ideal car has no air: absent in both
        EXPECT_TRUE(Metrics::IsAbsent(d.paired_verify.metrics.Get(name))) << name;
      } else {
        EXPECT_EQ(d.paired_verify.metrics.Get(name), value) << name;
      }
    }
    // The time figure is then the frequency model's own ideal figure.
    EXPECT_DOUBLE_EQ(d.time.Get("iso2631_wd_rms_front_m_s2"),
                     d.paired_search.metrics.Get("iso2631_wd_rms_front_m_s2"));
  }
}

}  // namespace
}  // namespace railopt
