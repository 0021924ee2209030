// What a study reads as a number to optimize, limit or report on must be
// computed by its model's configuration (Model::ComputesMetric): refused when
// the study is parsed otherwise, naming the metric and the key that computes
// it. A design whose goal is absent at that design fails, with its reason.
#include <gtest/gtest.h>

#include <string>

#include "test_files.h"
#include <railopt/runner/design/study_problem.h>
#include <railopt/runner/study/run.h>

namespace railopt {
namespace {

using testing::ExpectStudyError;
using testing::TempDir;

const std::string kVehicleStudy = std::string(RAILOPT_SOURCE_DIR) + "/studies/vehicle.toml";
const std::string kNotComputed = " is not computed by this configuration: set ";

// A design study of the local controller's velocity gain on studies/vehicle.toml.
std::string GainStudy(const std::string& kind, const std::string& set, const std::string& rest) {
  return "[study]\nkind = \"" + kind + "\"\nmodel = \"" + kVehicleStudy +
         "\"\nset = { \"control.law\" = \"local\"" + set +
         " }\n[[variables]]\nkey = \"control.cv\"\nlower = 0.0\nupper = 30000.0\n" + rest;
}

TEST(AbsentGoals, AnAggregateOverAScenarioThatDoesNotComputeItIsRefusedNamingTheScenario) {
  TempDir dir;
  const std::string path = dir.Write("robust.toml", GainStudy("optimize", "", R"toml([objective]
terms = [{ metric = "max(rms_front_accel_g)" }]
[[constraints]]
metric = "min(critical_speed_mph)"
min = 132.0
[[scenarios]]
name = "new"
[[scenarios]]
name = "worn"
set = { "vehicle.conicity" = 0.3, "solver.compute_critical_speed" = false }
)toml"));
  ExpectStudyError(path, "robust.toml", "metric",
                   "constraint `critical_speed_mph` (scenario 'worn' of min(critical_speed_mph))" +
                       kNotComputed + "solver.compute_critical_speed = true");
  // NAME@SCENARIO reads that scenario only.
  const std::string one = dir.Write("one.toml", GainStudy("optimize", "", R"toml([objective]
terms = [{ metric = "critical_speed_mph@worn", weight = -1.0 }]
[[scenarios]]
name = "new"
set = { "solver.compute_critical_speed" = true }
[[scenarios]]
name = "worn"
set = { "solver.compute_critical_speed" = false }
)toml"));
  ExpectStudyError(one, "one.toml", "metric", "(scenario 'worn' of critical_speed_mph@worn)");
}

TEST(AbsentGoals, AStepCheckSensitivityOrVerifyMetricNotComputedIsRefused) {
  TempDir dir;
  const std::string off = ", \"solver.compute_critical_speed\" = false";
  ExpectStudyError(dir.Write("step.toml", GainStudy("optimize", off, R"toml([objective]
terms = [{ metric = "rms_front_accel_g" }]
[step_check]
key = "solver.points_per_decade"
max_error_pct = 1.0
metrics = ["critical_speed_mph"]
)toml")),
                   "step.toml", "step_check.metrics",
                   "[step_check] metric `critical_speed_mph`" + kNotComputed +
                       "solver.compute_critical_speed = true");
  ExpectStudyError(dir.Write("sensitivity.toml", "[study]\nkind = \"sensitivity\"\nmodel = \"" +
                                                     kVehicleStudy + R"toml("
[[inputs]]
key = "vehicle.conicity"
distribution = "uniform"
lower = 0.03
upper = 0.1
[sensitivity]
samples = 8
metrics = ["rms_front_accel_g", "compressor_power_hp"]
)toml"),
                   "sensitivity.toml", "sensitivity.metrics",
                   "sensitivity output `compressor_power_hp`" + kNotComputed +
                       "actuator.dynamics = \"pneumatic\"");
  dir.Write("time.toml", "[study]\nmodel = \"vehicle-time\"\ninclude = [\"" +
                             std::string(RAILOPT_SOURCE_DIR) + "/studies/vehicle-time.toml\"]\n");
  ExpectStudyError(dir.Write("verify.toml", GainStudy("pareto", off, R"toml([objectives]
metrics = ["iso2631_wd_rms_front_m_s2", "rms_front_stroke_in"]
[verify]
model = "time.toml"
ride_metrics = ["avg_flow_lbm_s"]
)toml")),
                   "verify.toml", "verify.ride_metrics",
                   "[verify] ride metric `avg_flow_lbm_s` (model vehicle)" + kNotComputed +
                       "actuator.dynamics = \"pneumatic\"");
}

TEST(AbsentGoals, AReproducedFigureNotComputedIsRefused) {
  TempDir dir;
  const std::string path = dir.Write("repro.toml",
                                     "[study]\nkind = \"reproduce\"\n[[cases]]\n"
                                     "name = \"off\"\nmodel = \"" +
                                         std::string(RAILOPT_SOURCE_DIR) +
                                         R"toml(/studies/modes.toml"
set = { "solver.compute_critical_speed" = false }
expect = [{ metric = "critical_speed_mph", thesis = 197.0, tolerance_pct = 1.0, source = "test", reason = "test" }]
)toml");
  ExpectStudyError(path, "repro.toml", "cases[0].expect[0].metric",
                   "expected figure `critical_speed_mph` (case 'off')" + kNotComputed +
                       "solver.compute_critical_speed = true");
}

// A sweep has no goal of its own: its stand-in objective is a metric the model
// computes, so a modes sweep without the critical speed evaluates.
TEST(AbsentGoals, ASweepOfAModelWhoseFirstMetricIsAbsentEvaluates) {
  TempDir dir;
  const std::string path = dir.Write("sweep.toml", "[study]\nkind = \"sweep\"\nmodel = \"" +
                                                       std::string(RAILOPT_SOURCE_DIR) +
                                                       R"toml(/studies/modes.toml"
set = { "solver.compute_critical_speed" = false }
[[variables]]
key = "operation.speed_mph"
lower = 60.0
upper = 100.0
levels = 2
)toml");
  runner::RunOptions options;
  options.show_progress = false;
  const runner::StudyResult result = runner::RunStudy(path, options);
  ASSERT_EQ(result.cases.size(), 2u);
  for (const auto& c : result.cases) {
    ASSERT_TRUE(c.evaluation.ok()) << c.evaluation.reason;
    EXPECT_TRUE(Metrics::IsAbsent(c.evaluation.metrics.Get("critical_speed_mph")));
    EXPECT_GT(c.evaluation.metrics.Get("num_modes"), 0.0);
  }
}

// The goal is computed at the study's own design but not at every design of
// its space (no stroke at amplitude 0): that design fails, saying why.
TEST(AbsentGoals, ADesignWhoseGoalIsAbsentThereFailsWithTheReason) {
  TempDir dir;
  const std::string path = dir.Write("damping.toml", "[study]\nkind = \"optimize\"\nmodel = \"" +
                                                         std::string(RAILOPT_SOURCE_DIR) +
                                                         R"toml(/studies/stroke-disturbance.toml"
[[variables]]
key = "stroke.amplitude"
lower = 0.0
upper = 0.7
[objective]
terms = [{ metric = "equivalent_damping_lb_s_ft" }]
)toml");
  const runner::StudyProblem problem(path, {}, runner::Coordinates::kPhysical, 1);
  const optim::FitnessResult none = problem.Evaluate(std::vector<double>{0.0});
  EXPECT_FALSE(none.ok());
  EXPECT_EQ(none.status, EvaluationStatus::kInfeasibleDesign);
  EXPECT_NE(none.reason.find("equivalent_damping_lb_s_ft"), std::string::npos) << none.reason;
  const optim::FitnessResult some = problem.Evaluate(std::vector<double>{0.5});
  ASSERT_TRUE(some.ok()) << some.reason;
  EXPECT_GT(some.objective, 0.0);
}

}  // namespace
}  // namespace railopt
