// [[scenarios]] in design studies: every case carries NAME@SCENARIO and the
// aggregates, goals name them, bad input is refused by name, the recorder
// keeps them (cases --where reads them as written) and a stopped study
// resumes to the uninterrupted result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "test_files.h"
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::StudyErrorOf;
using railopt::testing::TempDir;
using railopt::testing::WriteOscillatorStudy;

const char* const kMassScenarios = railopt::testing::kOscillatorMassScenarios;

std::string DampingSweep(const std::string& scenarios) {
  return railopt::testing::OscillatorDampingGrid(4) + "[sweep]\nmethod = \"grid\"\n" + scenarios;
}

TEST(ScenarioStudy, EveryCaseCarriesEachScenarioAndTheAggregates) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "sweep.toml", DampingSweep(kMassScenarios));
  const auto result = RunStudy(path, {});
  ASSERT_EQ(result.cases.size(), 4u);
  // c = -50 is unstable in both scenarios: the first one fails the design.
  EXPECT_FALSE(result.cases[0].evaluation.ok());
  EXPECT_EQ(result.cases[0].evaluation.reason.rfind("scenario 'light': ", 0), 0u)
      << result.cases[0].evaluation.reason;
  const Metrics& m = result.cases[1].evaluation.metrics;
  ASSERT_TRUE(result.cases[1].evaluation.ok()) << result.cases[1].evaluation.reason;
  EXPECT_EQ(m.Find("rms_velocity_in_s"), nullptr) << "a plain name would not say which scenario";
  const double light = m.Get("rms_velocity_in_s@light"), heavy = m.Get("rms_velocity_in_s@heavy");
  // rms x' = sqrt(G / (4 m c)): four times the mass, half the velocity.
  EXPECT_NEAR(light / heavy, 2.0, 1e-12);
  EXPECT_EQ(m.Get("max(rms_velocity_in_s)"), light);
  EXPECT_EQ(m.Get("min(rms_velocity_in_s)"), heavy);
  EXPECT_DOUBLE_EQ(m.Get("mean(rms_velocity_in_s)"), (light + 3.0 * heavy) / 4.0);
  EXPECT_EQ(m.size(), 4u * 5u);  // 4 model metrics x (2 scenarios + 3 aggregates)
}

TEST(ScenarioStudy, AnOptimizationUsesTheAggregatesByName) {
  TempDir dir;
  const auto path =
      WriteOscillatorStudy(dir, "robust.toml",
                           railopt::testing::OscillatorRobustDamping(
                               "max(rms_velocity_in_s)", "max(damping_ratio)", kMassScenarios));
  const auto result = RunStudy(path, {});
  ASSERT_TRUE(result.goal_met);
  const auto& best = result.cases.front();
  ASSERT_EQ(best.inputs.size(), 1u);
  // COBYLA's tolerance on the unit box: 350 x 1e-6 lbf-s/in; 0.01 leaves room.
  EXPECT_NEAR(std::get<double>(best.inputs[0].second), 0.4 * std::sqrt(2500.0 * 50.0), 0.01);
  EXPECT_NEAR(best.evaluation.metrics.Get("damping_ratio@light"), 0.2, 1e-6);
}

// A pareto study names the aggregates as its objectives and constraints too;
// each case of its front carries every scenario's metrics, and the
// aggregates are theirs (weights 1 and 3: kOscillatorMassScenarios).
TEST(ScenarioStudy, AParetoStudyOverScenariosTradesTheAggregates) {
  std::string text = railopt::testing::OscillatorPareto("nsga2", "", "") + kMassScenarios;
  const std::vector<std::pair<std::string, std::string>> names = {
      {"rms_displacement_in", "max"}, {"natural_frequency_hz", "mean"}, {"damping_ratio", "max"}};
  for (const auto& [plain, aggregate] : names) {
    const std::string quoted = "\"" + plain + "\"";
    const size_t at = text.find(quoted);
    ASSERT_NE(at, std::string::npos) << plain;
    text.replace(at, quoted.size(), "\"" + aggregate + "(" + plain + ")\"");
  }
  TempDir dir;
  const auto result = RunStudy(WriteOscillatorStudy(dir, "pareto.toml", text), {});
  size_t checked = 0;
  for (const auto& c : result.cases) {
    if (!c.evaluation.ok()) continue;
    const auto& m = c.evaluation.metrics;
    const double light = m.Get("rms_displacement_in@light"),
                 heavy = m.Get("rms_displacement_in@heavy");
    EXPECT_EQ(m.Get("max(rms_displacement_in)"), std::max(light, heavy)) << c.name;
    // The weighted mean of two values: a few roundings, 1e-12 relative.
    const double mean =
        (m.Get("natural_frequency_hz@light") + 3.0 * m.Get("natural_frequency_hz@heavy")) / 4.0;
    EXPECT_NEAR(m.Get("mean(natural_frequency_hz)"), mean, 1e-12 * mean) << c.name;
    EXPECT_LE(m.Get("max(damping_ratio)"), 0.3 * (1 + 1e-6)) << c.name;  // the constraint held
    ++checked;
  }
  EXPECT_GE(checked, 3u) << "a front of a few designs";
}

TEST(ScenarioStudy, BadScenariosAndNamesAreRefusedNamingThem) {
  TempDir dir;
  dir.Write("osc.toml", railopt::testing::kOscillatorStudy);
  auto error_of = [&](const std::string& text) {
    return StudyErrorOf(dir.Write("bad.toml", text));
  };
  const std::vector<std::pair<std::string, std::string>> bad = {
      {DampingSweep("[[scenarios]]\nname = \"a\"\nspeed = 3.0\n"), "scenarios[0].speed"},
      {DampingSweep("[[scenarios]]\nname = \"a\"\nset = { \"oscillator.mas\" = 600.0 }\n"),
       "oscillator.mas"},
      {DampingSweep("[[scenarios]]\nname = \"a\"\nset = { \"oscillator.mass\" = -1.0 }\n"),
       "oscillator.mass"},
      {DampingSweep("[[scenarios]]\nname = \"a\"\n[[scenarios]]\nname = \"a\"\n"),
       "duplicate scenario name 'a'"},
      {DampingSweep("[[scenarios]]\nname = \"a b\"\n"), "scenario name 'a b'"},
      {DampingSweep("[[scenarios]]\nset = { \"oscillator.damping\" = 9.0 }\nname = \"a\"\n"),
       "sets a design variable"},
      {railopt::testing::OscillatorRobustDamping("max(rms_speed_in_s)", "max(damping_ratio)",
                                                 kMassScenarios),
       "the model has no metric 'rms_speed_in_s'"},
      {railopt::testing::OscillatorRobustDamping("max(rms_velocity_in_s)", "damping_ratio@worn",
                                                 kMassScenarios),
       "no scenario 'worn'"},
      {railopt::testing::OscillatorRobustDamping("rms_velocity_in_s", "max(damping_ratio)",
                                                 kMassScenarios),
       "differs between the [[scenarios]]"},
      {railopt::testing::OscillatorRobustDamping("max(rms_velocity_in_s)", "max(damping_ratio)",
                                                 "[scenarios]\nname = 1\n"),
       "expected [[scenarios]]"},
  };
  for (const auto& [text, expected] : bad) {
    const std::string error = error_of(text);
    EXPECT_NE(error.find(expected), std::string::npos)
        << "expected '" << expected << "' in '" << error << "'";
    EXPECT_NE(error.find("bad.toml"), std::string::npos) << error;
  }
  const std::string verify = error_of(railopt::testing::OscillatorRobustDamping(
      "max(rms_velocity_in_s)", "max(damping_ratio)",
      std::string(kMassScenarios) + "[verify]\nmodel = \"osc.toml\"\n"));
  EXPECT_NE(verify.find("[verify]"), std::string::npos) << verify;
}

TEST(ScenarioStudy, CasesWhereReadsTheNamesAsWritten) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "sweep.toml", DampingSweep(kMassScenarios));
  RunOptions options;
  options.out_dir = dir.path() + "/out";
  options.show_progress = false;
  const auto result = RunStudy(path, options);
  const double threshold = result.cases[2].evaluation.metrics.Get("max(rms_velocity_in_s)");
  const auto reader = CaseReader::Open(options.out_dir);
  char bound[32];
  std::snprintf(bound, sizeof bound, "%.17g", threshold);  // exact: the recorder's own digits
  const auto chosen = reader->Cases("max(rms_velocity_in_s) >= " + std::string(bound) +
                                    " AND rms_velocity_in_s@heavy > 0 AND status = 'ok'");
  ASSERT_EQ(chosen.size(), 2u);  // designs 1 and 2: less damping, more velocity
  for (const auto& c : chosen) {
    EXPECT_GE(c.metrics.Get("max(rms_velocity_in_s)"), threshold * (1 - 1e-6));
  }
  EXPECT_EQ(reader->Cases("reason LIKE 'scenario ''light''%'").size(), 1u);
}

TEST(ScenarioStudy, QuotingLeavesLiteralsAndOtherNamesAlone) {
  const std::vector<std::string> names = {"x_g@a", "x_g@a-1", "max(x_g)", "x_g", "y"};
  EXPECT_EQ(QuoteColumnNames("max(x_g) < 1 AND x_g@a-1 > x_g@a - 1", names),
            "\"max(x_g)\" < 1 AND \"x_g@a-1\" > \"x_g@a\" - 1");
  EXPECT_EQ(QuoteColumnNames("reason = 'max(x_g)' AND \"x_g@a\" > 0", names),
            "reason = 'max(x_g)' AND \"x_g@a\" > 0");
  EXPECT_EQ(QuoteColumnNames("ymax(x_g) > 0", names), "ymax(x_g) > 0");
  EXPECT_EQ(QuoteColumnNames("y > 0", names), "y > 0");
}

// Budget spent during the run: the resumed study over scenarios gives the
// uninterrupted result, and each design is recorded once, with every scenario.
TEST(ScenarioStudy, AStoppedStudyResumesToTheSameResult) {
  TempDir dir;
  dir.Write("osc.toml", railopt::testing::kOscillatorStudy);
  const std::string busy = R"(
[[scenarios]]
name = "slow"
set = { "oscillator.mass" = 600.0, "solver.busy_s" = 0.02 }
[[scenarios]]
name = "fast"
)";
  const auto path =
      dir.Write("robust.toml", railopt::testing::OscillatorRobustDamping(
                                   "max(rms_velocity_in_s)", "max(damping_ratio)", busy));
  RunOptions options;
  options.threads = 2;
  options.show_progress = false;
  const auto reference = ToJson(RunStudy(path, options));
  options.out_dir = dir.path() + "/out";
  // Each COBYLA start takes about 12 designs, one after the other, and each
  // design's slow pair 20 ms: a start lasts at least 0.24 s however fast
  // the machine, so a 0.1 s budget stops the study mid-run.
  options.max_wall_time_s = 0.1;
  const auto stopped = ToJson(RunStudy(path, options));
  EXPECT_EQ(stopped["summary"]["termination"], "wall-time-budget");
  const long recorded = CaseReader::Open(options.out_dir)->Count();
  EXPECT_LT(recorded, reference["summary"]["evaluations"].get<long>()) << "stopped mid-run";
  options.max_wall_time_s = 0.0;
  options.resume = true;
  const auto resumed = ToJson(RunStudy(path, options));
  EXPECT_GE(resumed["summary"]["replayed_evaluations"].get<long>(), recorded);
  ASSERT_EQ(resumed["cases"].size(), reference["cases"].size());
  for (size_t i = 0; i < reference["cases"].size(); ++i) {
    EXPECT_EQ(resumed["cases"][i]["inputs"], reference["cases"][i]["inputs"]) << i;
    EXPECT_EQ(resumed["cases"][i]["metrics"], reference["cases"][i]["metrics"]) << i;
  }
  for (const auto& c : CaseReader::Open(options.out_dir)->Cases("status = 'ok'")) {
    ASSERT_NE(c.metrics.Find("rms_velocity_in_s@slow"), nullptr);
    ASSERT_NE(c.metrics.Find("mean(damping_ratio)"), nullptr);
  }
}

}  // namespace
}  // namespace railopt::runner
