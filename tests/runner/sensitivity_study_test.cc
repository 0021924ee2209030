// The sensitivity study kind over the oscillator: the summary's contract, the
// estimates equal the estimators applied to the model's own evaluations of
// the plan, an input a metric does not depend on has exactly zero indices and
// effects, bad input is refused naming the key, and a stopped study resumes
// to the uninterrupted estimates.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "test_files.h"
#include <railopt/optim/model_problem.h>
#include <railopt/runner/kinds/sensitivity/sensitivity_study.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::StudyErrorOf;
using railopt::testing::TempDir;
using railopt::testing::WriteOscillatorStudy;

// `set`: a line of the [study] table.
std::string Inputs(const std::string& set = "") {
  return R"([study]
kind = "sensitivity"
model = "osc.toml"
)" + set +
         R"(
[[inputs]]
key = "oscillator.damping"
distribution = "uniform"
lower = 150.0
upper = 250.0
[[inputs]]
key = "oscillator.mass"
distribution = "lognormal"
mean = 1200.0
std = 120.0
[[inputs]]
key = "oscillator.stiffness"
distribution = "triangular"
lower = 2000.0
mode = 2500.0
upper = 3200.0
)";
}

std::string SensitivityStudy(const std::string& method, int samples, const std::string& extra = "",
                             const std::string& set = "") {
  return Inputs(set) + extra + "[sensitivity]\nmethod = \"" + method +
         "\"\nsamples = " + std::to_string(samples) +
         "\nseed = 4\nbootstrap = 200\nmetrics = [\"rms_velocity_in_s\", "
         "\"natural_frequency_hz\"]\n";
}

RunOptions Quiet(const std::string& out = "") {
  RunOptions options;
  options.show_progress = false;
  options.threads = 2;
  options.out_dir = out;
  return options;
}

TEST(SensitivityStudy, TheSummaryHoldsIndicesAndStatisticsPerMetric) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "sens.toml", SensitivityStudy("sobol", 256));
  const auto json = ToJson(RunStudy(path, Quiet(dir.path() + "/out")));
  const auto& s = json["summary"];
  EXPECT_EQ(s["evaluations"], 256 * (3 + 2) + 1);  // N (k + 2) and the nominal design
  EXPECT_EQ(CaseReader::Open(dir.path() + "/out")->Count(), 256 * 5 + 1);
  EXPECT_EQ(s["termination"], "complete");
  for (const char* metric : {"rms_velocity_in_s", "natural_frequency_hz"}) {
    for (const char* key : {"oscillator.damping", "oscillator.mass", "oscillator.stiffness"}) {
      const auto& index = s["indices"][metric][key];
      for (const char* field : {"first", "total"}) EXPECT_TRUE(index[field].is_number()) << key;
      for (const char* field : {"first_ci", "total_ci"}) {
        ASSERT_EQ(index[field].size(), 2u) << key;
        EXPECT_LE(index[field][0].get<double>(), index[field][1].get<double>());
      }
    }
    EXPECT_TRUE(s["mean"][metric].is_number());
    EXPECT_GT(s["std"][metric].get<double>(), 0.0);
    for (const char* q : {"5", "50", "95"}) EXPECT_TRUE(s["quantiles"][metric][q].is_number());
    EXPECT_LT(s["quantiles"][metric]["5"].get<double>(),
              s["quantiles"][metric]["95"].get<double>());
  }
  // The natural frequency sqrt(k/m) / 2 pi does not depend on the damping:
  // f(AB_damping) = f(A) row by row, so both its indices are exactly 0.
  EXPECT_EQ(s["indices"]["natural_frequency_hz"]["oscillator.damping"]["first"], 0.0);
  EXPECT_EQ(s["indices"]["natural_frequency_hz"]["oscillator.damping"]["total"], 0.0);
  ASSERT_EQ(json["cases"].size(), 1u);
  EXPECT_EQ(json["cases"][0]["name"], "nominal");
}

// The kind's point estimates are the estimators applied to the model's own
// evaluations of the plan's points (values at the distributions' quantiles).
TEST(SensitivityStudy, EstimatesAreTheEstimatorsOfThePlansEvaluations) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "sens.toml", SensitivityStudy("sobol", 128));
  const auto spec = ParseStudy(ReadStudySource(path), Quiet());
  const auto& sensitivity = static_cast<const SensitivitySpec&>(*spec);
  const SensitivityPoints points = MakeSensitivityPoints(sensitivity);
  const ResolvedModel resolved = Resolve(sensitivity.study.model_study, sensitivity.study.set);
  const auto problem = optim::ModelProblem::MetricsOnly(
      resolved.model->Clone(), resolved.parameters, sensitivity.study.space);
  std::vector<double> velocity;
  for (size_t p = 0; p + 1 < points.values.size(); ++p) {
    velocity.push_back(problem->Fitness(points.values[p]).metrics.Get("rms_velocity_in_s"));
  }
  const auto direct = optim::EstimateSobol(points.sobol, velocity, {10, 0.95, 1});
  const auto json = ToJson(RunStudy(path, Quiet()));
  const auto& s = json["summary"];
  const char* keys[] = {"oscillator.damping", "oscillator.mass", "oscillator.stiffness"};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s["indices"]["rms_velocity_in_s"][keys[i]]["first"], direct.factors[i].first);
    EXPECT_EQ(s["indices"]["rms_velocity_in_s"][keys[i]]["total"], direct.factors[i].total);
  }
  EXPECT_EQ(s["mean"]["rms_velocity_in_s"],
            optim::Statistics({velocity.begin(), velocity.begin() + 256}).mean);
  // The lognormal mass's values: its quantiles at the plan's uniforms.
  EXPECT_EQ(points.values[0][1],
            sensitivity.joint->marginal(1).Quantile(points.sobol.points[0][1]));
}

TEST(SensitivityStudy, MorrisEffectsOfAnInputAMetricIgnoresAreZero) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "morris.toml", SensitivityStudy("morris", 20));
  const auto json = ToJson(RunStudy(path, Quiet()));
  const auto& s = json["summary"];
  EXPECT_EQ(s["evaluations"], 20 * (3 + 1) + 1);
  const auto& damping = s["elementary_effects"]["natural_frequency_hz"]["oscillator.damping"];
  EXPECT_EQ(damping["mu_star"], 0.0);
  EXPECT_EQ(damping["effects"], 20);
  // rms velocity falls with damping and mass: negative effects, mu* = |mu|.
  const auto& velocity = s["elementary_effects"]["rms_velocity_in_s"]["oscillator.damping"];
  EXPECT_LT(velocity["mu"].get<double>(), 0.0);
  EXPECT_NEAR(velocity["mu_star"].get<double>(), -velocity["mu"].get<double>(), 1e-15);
  EXPECT_FALSE(s.contains("indices"));
}

TEST(SensitivityStudy, CorrelatedInputsShareTheirGroupsIndices) {
  TempDir dir;
  const std::string correlation =
      "[[correlations]]\nkeys = [\"oscillator.mass\", \"oscillator.stiffness\"]\nrho = 0.6\n";
  const auto path =
      WriteOscillatorStudy(dir, "corr.toml", SensitivityStudy("sobol", 128, correlation));
  const auto json = ToJson(RunStudy(path, Quiet()));
  const auto& s = json["summary"];
  EXPECT_EQ(s["evaluations"], 128 * (2 + 2) + 1);  // two factors: damping, {mass, stiffness}
  const auto& by_key = s["indices"]["rms_velocity_in_s"];
  EXPECT_EQ(by_key["oscillator.mass"]["first"], by_key["oscillator.stiffness"]["first"]);
  EXPECT_EQ(by_key["oscillator.mass"]["group"],
            (nlohmann::json{"oscillator.mass", "oscillator.stiffness"}));
  EXPECT_FALSE(by_key["oscillator.damping"].contains("group"));
}

TEST(SensitivityStudy, BadInputIsRefusedNamingTheKey) {
  TempDir dir;
  dir.Write("osc.toml", railopt::testing::kOscillatorStudy);
  auto with_input = [](const std::string& input) {
    return std::string(R"([study]
kind = "sensitivity"
model = "osc.toml"
[[inputs]]
)") + input +
           "[sensitivity]\nsamples = 16\n";
  };
  const std::vector<std::pair<std::string, std::string>> bad = {
      {with_input("key = \"oscillator.damping\"\ndistribution = \"weibull\"\n"),
       "unknown distribution 'weibull'"},
      {with_input("key = \"oscillator.damping\"\ndistribution = \"normal\"\nmean = 1.0\n"),
       "inputs[0].std"},
      {with_input("key = \"oscillator.damping\"\ndistribution = \"normal\"\nmean = 1.0\nstd = "
                  "1.0\nlower = 0.0\n"),
       "takes no lower"},
      {with_input("key = \"oscillator.damping\"\ndistribution = \"uniform\"\nlower = 2.0\nupper "
                  "= 1.0\n"),
       "lower must be below upper"},
      {with_input("key = \"oscillator.mas\"\ndistribution = \"uniform\"\nlower = 1.0\nupper = "
                  "2.0\n"),
       "oscillator.mas"},
      {with_input("key = \"oscillator.mass\"\ndistribution = \"uniform\"\nlower = -1.0\nupper = "
                  "2.0\n"),
       "oscillator.mass"},
      {SensitivityStudy("sobol", 16)
           .replace(SensitivityStudy("sobol", 16).find("rms_velocity"), 12, "rms_speedy_x"),
       "no metric 'rms_speedy_x"},
      {SensitivityStudy("morris", 16,
                        "[[correlations]]\nkeys = [\"oscillator.mass\", "
                        "\"oscillator.stiffness\"]\nrho = 0.6\n"),
       "need method = \"sobol\""},
      {SensitivityStudy("sobol", 16,
                        "[[correlations]]\nkeys = [\"oscillator.mass\", "
                        "\"excitation.force_psd\"]\nrho = 0.6\n"),
       "'excitation.force_psd' is no [[inputs]] key"},
      {SensitivityStudy("sobol", 1), "sensitivity.samples"},
      {SensitivityStudy("sobyl", 16), "sensitivity.method"},
  };
  for (const auto& [text, expected] : bad) {
    const std::string error = StudyErrorOf(dir.Write("bad.toml", text));
    EXPECT_NE(error.find(expected), std::string::npos)
        << "expected '" << expected << "' in '" << error << "'";
    EXPECT_NE(error.find("bad.toml"), std::string::npos) << error;
  }
}

TEST(SensitivityStudy, AStoppedStudyResumesToTheSameEstimates) {
  TempDir dir;
  // 0.5 ms of CPU per evaluation: 641 samples take ~160 ms on two threads,
  // and a 0.06 s budget stops the run part way.
  const auto path = WriteOscillatorStudy(
      dir, "sens.toml", SensitivityStudy("sobol", 128, "", "set = { \"solver.busy_s\" = 0.0005 }"));
  const auto reference = ToJson(RunStudy(path, Quiet()));
  RunOptions options = Quiet(dir.path() + "/out");
  options.max_wall_time_s = 0.06;
  const auto stopped = ToJson(RunStudy(path, options));
  EXPECT_FALSE(stopped["summary"].contains("indices")) << "no estimates from part of the plan";
  options.max_wall_time_s = 0.0;
  options.resume = true;
  const auto resumed = ToJson(RunStudy(path, options));
  EXPECT_EQ(resumed["summary"]["indices"], reference["summary"]["indices"]);
  EXPECT_EQ(resumed["summary"]["quantiles"], reference["summary"]["quantiles"]);
}

}  // namespace
}  // namespace railopt::runner
