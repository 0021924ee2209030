// [verify] of a whole front: every design passes or fails by the rules
// (evaluation, bump-stop contact rate, ride against the claim), paired seeds,
// every-Nth, the JSON and CSV fields, bad keys; refinement's convergence and
// its resume. On two cheap models whose ratios are known in closed form, and
// on the analytic oscillator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/model/model_registry.h>
#include <railopt/runner/design/verification.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt {
namespace {

using runner::RunOptions;
using runner::RunStudy;
using runner::VerifiedDesign;
using testing::TempDir;

// Two models with the shape of the frequency-domain and the time-domain car,
// each figure a closed form of the design x in [0, 1]:
//   echo-linear (search): ride_m_s2 = (1 - x/2) * 1.05 with the pneumatic
//     actuator (1 with the ideal one), power_hp = 10 + 30 x^2,
//     bumpstop_contact_rate_per_min = x;
//   echo-time (verify): ride_m_s2 = (1 - x/2) * 1.10 (1 ideal) * n, with n a
//     realization "noise" of the track seed and the realizations, which only
//     the same seeds cancel; power_hp as the linear one; bumpstop_contacts =
//     2 x per minute of statistics, per realization, and the moments' rate
//     bumpstop_contact_rate_per_min = 2 x +- 0.05; seed_used,
//     realizations_used, minutes_used echo the track record; the pneumatic
//     actuator at x > 0.9 empties a chamber (an infeasible design).
// Their actuator.dynamics, the two of the car's a test needs.
enum class EchoDynamics { kIdeal, kPneumatic };
constexpr EnumName<EchoDynamics> kEchoDynamicsNames[] = {{EchoDynamics::kIdeal, "ideal"},
                                                         {EchoDynamics::kPneumatic, "pneumatic"}};
constexpr std::span<const EnumName<EchoDynamics>> EnumNames(EchoDynamics) {
  return kEchoDynamicsNames;
}

class EchoModel final : public Model {
 public:
  explicit EchoModel(bool time) : time_(time) {
    schema_.Add(ParameterSpec::Real("design.x", "-", 0.5, "x", "the design").Range(0.0, 1.0));
    schema_.Add(ParameterSpec::Choice("actuator.dynamics", EchoDynamics::kPneumatic, "actuator"));
    if (!time) return;
    schema_.Add(ParameterSpec::Integer("track.seed", 1, "", "first seed"));
    schema_.Add(ParameterSpec::Integer("track.realizations", 4, "", "realizations"));
    schema_.Add(ParameterSpec::Real("sim.duration", "s", 60.0, "T", "record").Positive());
    schema_.Add(ParameterSpec::Real("sim.warmup", "s", 5.0, "", "discarded").NonNegative());
  }
  std::string_view name() const override { return time_ ? "echo-time" : "echo-linear"; }
  std::string_view description() const override { return "test model"; }
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::vector<std::string> metric_names() const override {
    if (!time_) return {"ride_m_s2", "power_hp", "bumpstop_contact_rate_per_min"};
    return {"ride_m_s2",
            "power_hp",
            "bumpstop_contacts",
            "bumpstop_contact_rate_per_min",
            "bumpstop_contact_rate_per_min.std_error",
            "seed_used",
            "realizations_used",
            "minutes_used"};
  }
  Evaluation Evaluate(const ParameterSet& p, const EvaluationOptions&) const override {
    const double x = p.Real("design.x");
    const bool pneumatic = p.Choice<EchoDynamics>("actuator.dynamics") == EchoDynamics::kPneumatic;
    Evaluation e;
    if (!time_) {
      e.metrics.Add("ride_m_s2", (1.0 - 0.5 * x) * (pneumatic ? 1.05 : 1.0));
      e.metrics.Add("power_hp", 10.0 + 30.0 * x * x);
      e.metrics.Add("bumpstop_contact_rate_per_min", x);
      return e;
    }
    if (pneumatic && x > 0.9) {
      return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign,
                                 "track seed 1: stroke 1.542 in leaves no chamber volume");
    }
    const auto seed = static_cast<double>(p.Integer("track.seed"));
    const auto realizations = static_cast<double>(p.Integer("track.realizations"));
    const double minutes = (p.Real("sim.duration") - p.Real("sim.warmup")) / 60.0;
    const double noise = 1.0 + 0.05 * std::sin(1.7 * seed + 0.3 * realizations);
    e.metrics.Add("ride_m_s2", (1.0 - 0.5 * x) * (pneumatic ? 1.10 : 1.0) * noise);
    e.metrics.Add("power_hp", 10.0 + 30.0 * x * x);
    e.metrics.Add("bumpstop_contacts", 2.0 * x * minutes);
    e.metrics.Add("bumpstop_contact_rate_per_min", 2.0 * x);
    e.metrics.Add("bumpstop_contact_rate_per_min.std_error", 0.05);
    e.metrics.Add("seed_used", seed);
    e.metrics.Add("realizations_used", realizations);
    e.metrics.Add("minutes_used", minutes);
    return e;
  }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<EchoModel>(time_); }

 private:
  bool time_;
  ParameterSchema schema_;
};

void RegisterEchoModels() {
  static const bool registered = [] {
    RegisterModel("echo-linear", [] { return std::make_unique<EchoModel>(false); });
    RegisterModel("echo-time", [] { return std::make_unique<EchoModel>(true); });
    return true;
  }();
  (void)registered;
}

// A pareto study of echo-linear verified on echo-time: every x is on the
// front (ride falls, power rises with x); the contact rate is constrained at 1
// per minute, which the search model always meets and the verify model
// exceeds above x = 0.5. `verify` is the [verify] table's extra lines.
std::string EchoStudy(const TempDir& dir, const std::string& verify) {
  RegisterEchoModels();
  dir.Write("linear.toml", "[study]\nmodel = \"echo-linear\"\n");
  dir.Write("time.toml", "[study]\nmodel = \"echo-time\"\n");
  return dir.Write("echo.toml", R"([study]
kind = "pareto"
model = "linear.toml"
[[variables]]
key = "design.x"
lower = 0.0
upper = 1.0
[objectives]
metrics = ["ride_m_s2", "power_hp"]
reference_point = [1.2, 50.0]
[[constraints]]
metric = "bumpstop_contact_rate_per_min"
max = 1.0
[optimizer]
method = "nsga2"
population = 20
max_evaluations = 200
seed = 1
[verify]
model = "time.toml"
)" + verify);
}

RunOptions Quiet() {
  RunOptions options;
  options.show_progress = false;
  return options;
}

double X(const VerifiedDesign& d) { return d.inputs.at(0).second; }

TEST(VerifyFront, EveryDesignPassesOrFailsByTheRulesWithItsReason) {
  TempDir dir;
  const runner::StudyResult result =
      RunStudy(EchoStudy(dir, "designs = \"front\"\npaired_seeds = true\n"), Quiet());
  ASSERT_TRUE(VerificationOf(result));
  const auto& v = *VerificationOf(result);
  // 10 min of 55 s records: 11 realizations, 10.08 min.
  EXPECT_EQ(v.realizations, 11);
  EXPECT_EQ(v.max_contact_rate_per_min, 1.0);
  EXPECT_NE(v.contact_limit_from.find("bumpstop_contact_rate_per_min"), std::string::npos);
  EXPECT_EQ(v.ride_metrics, std::vector<std::string>{"ride_m_s2"});
  ASSERT_GE(v.verified.size(), 10u);
  int passed = 0, travel = 0, contacts = 0;
  for (const auto& d : v.verified) {
    const double x = X(d);
    EXPECT_DOUBLE_EQ(d.verified_duration_min, 11 * 55.0 / 60.0);
    if (x > 0.9) {
      ++travel;
      EXPECT_FALSE(d.passed);
      EXPECT_EQ(d.failures, std::vector<std::string>{"evaluation"}) << x;
      EXPECT_NE(d.failure_reason.find("infeasible-design"), std::string::npos) << d.failure_reason;
      EXPECT_NE(d.failure_reason.find("leaves no chamber volume"), std::string::npos);
      EXPECT_FALSE(d.paired) << "no reference run for a design that failed";
    } else if (2.0 * x - 1.645 * 0.05 > 1.0 + 1e-9) {
      // The moments' rate 2x +- 0.05 lies above the limit 1 at 95 % confidence.
      ++contacts;
      EXPECT_FALSE(d.passed);
      EXPECT_EQ(d.failures, std::vector<std::string>{"contact-rate"}) << x;
      EXPECT_NEAR(d.contact_rate_per_min, 2.0 * x, 1e-12);
      EXPECT_NEAR(d.contact_rate_estimate_per_min, 2.0 * x, 1e-12);
      EXPECT_EQ(d.contact_rate_estimate_std_error_per_min, 0.05);
      EXPECT_NE(d.failure_reason.find("above the limit 1 per min"), std::string::npos)
          << d.failure_reason;
    } else if (2.0 * x <= 1.0) {
      // At or below the limit, neither the moments nor the count can show it exceeded.
      ++passed;
      EXPECT_TRUE(d.passed) << x << ": " << d.failure_reason;
      EXPECT_TRUE(d.failure_reason.empty());
    } else {
      // Above the limit but within the estimate's noise: not evidence.
      ++passed;
      EXPECT_TRUE(d.passed) << x << ": " << d.failure_reason;
    }
    if (d.passed) {
      EXPECT_TRUE(d.on_verified_front) << "every x is non-dominated";
    }
  }
  EXPECT_GT(passed, 0);
  EXPECT_GT(travel, 0);
  EXPECT_GT(contacts, 0);
  EXPECT_EQ(v.passed, passed);
  // A tighter ride tolerance than the time/linear ratio 1.10 / 1.05 = 1.0476
  // fails every design that reaches the ride rule.
  const runner::StudyResult tight = RunStudy(
      EchoStudy(dir, "designs = \"front\"\npaired_seeds = true\nride_tolerance = 0.04\n"), Quiet());
  for (const auto& d : VerificationOf(tight)->verified) {
    if (X(d) > 0.9) continue;
    EXPECT_FALSE(d.passed);
    EXPECT_NE(std::find(d.failures.begin(), d.failures.end(), "ride"), d.failures.end()) << X(d);
    EXPECT_NE(d.failure_reason.find("4.76 % above the search's claim"), std::string::npos)
        << d.failure_reason;
  }
  EXPECT_EQ(VerificationOf(tight)->passed, 0);
}

TEST(VerifyFront, PairedSeedsGiveBothRunsTheSameSeedsAndCancelTheirNoise) {
  TempDir dir;
  const runner::StudyResult paired =
      RunStudy(EchoStudy(dir, "designs = \"every-2nd\"\npaired_seeds = true\n"), Quiet());
  ASSERT_TRUE(VerificationOf(paired));
  for (const auto& d : VerificationOf(paired)->verified) {
    if (!d.verify.ok()) continue;
    ASSERT_TRUE(d.paired);
    EXPECT_EQ(d.paired_verify.metrics.Get("seed_used"), d.verify.metrics.Get("seed_used"));
    EXPECT_EQ(d.paired_verify.metrics.Get("realizations_used"), 11.0);
    EXPECT_EQ(d.verify.metrics.Get("realizations_used"), 11.0);
    EXPECT_EQ(d.paired_verify.metrics.Get("minutes_used"), d.verify.metrics.Get("minutes_used"));
    // ideal search * pneumatic time / ideal time = (1 - x/2) 1.10: the noise
    // cancels only when both time runs had the same seeds (1e-12: rounding).
    const double x = X(d);
    EXPECT_NEAR(d.time.Get("ride_m_s2"), (1.0 - 0.5 * x) * 1.10, 1e-12);
    EXPECT_EQ(d.time.Get("power_hp"), d.verify.metrics.Get("power_hp")) << "ideal reports no 0";
  }
  // Without pairing, the time figure is the verify model's own, noise included.
  const runner::StudyResult plain = RunStudy(EchoStudy(dir, "designs = \"every-2nd\"\n"), Quiet());
  for (const auto& d : VerificationOf(plain)->verified) {
    if (!d.verify.ok()) continue;
    EXPECT_FALSE(d.paired);
    EXPECT_EQ(d.time.Get("ride_m_s2"), d.verify.metrics.Get("ride_m_s2"));
  }
}

TEST(VerifyFront, EveryNthPicksFrontDesignsZeroNTwoN) {
  TempDir dir;
  const runner::StudyResult all = RunStudy(EchoStudy(dir, "designs = \"front\"\n"), Quiet());
  const size_t front = VerificationOf(all)->verified.size();
  ASSERT_GE(front, 10u);
  for (const auto& [text, n] : {std::pair{"every-1st", 1}, {"every-3rd", 3}, {"every-4th", 4}}) {
    const runner::StudyResult some =
        RunStudy(EchoStudy(dir, "designs = \"" + std::string(text) + "\"\n"), Quiet());
    const auto& verified = VerificationOf(some)->verified;
    ASSERT_EQ(verified.size(), (front + n - 1) / n) << text;
    for (size_t k = 0; k < verified.size(); ++k) {
      char role[32];
      std::snprintf(role, sizeof role, "front-%03zu", k * n);
      EXPECT_EQ(verified[k].role, role) << text;
      EXPECT_EQ(verified[k].point, VerificationOf(all)->verified[k * n].point) << text;
    }
  }
}

TEST(VerifyFront, JsonAndCsvCarryEachDesignsOutcome) {
  TempDir dir;
  RunOptions options = Quiet();
  options.out_dir = dir.path() + "/out";
  const runner::StudyResult result =
      RunStudy(EchoStudy(dir, "designs = \"front\"\npaired_seeds = true\n"), options);
  const nlohmann::json v = runner::ToJson(result)["verification"];
  EXPECT_EQ(v["paired_seeds"], true);
  EXPECT_EQ(v["realizations"], 11);
  EXPECT_EQ(v["passed"], VerificationOf(result)->passed);
  size_t on_front = 0;
  for (const auto& d : v["verified"]) {
    for (const char* key : {"role", "inputs", "search_metrics", "verify_metrics", "time_metrics",
                            "passed", "failure_reason", "failures", "on_verified_front",
                            "contact_rate_per_min", "verified_duration_min"}) {
      EXPECT_TRUE(d.contains(key)) << key;
    }
    EXPECT_EQ(d["passed"].get<bool>(), d["failure_reason"].is_null());
    if (d["passed"].get<bool>()) {
      EXPECT_TRUE(d.contains("paired"));
    }
    on_front += d["on_verified_front"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(v["verified_front"].size(), on_front);
  EXPECT_GT(v["verified_hypervolume"].get<double>(), 0.0);
  // Read back, the same verification.
  EXPECT_EQ(runner::ToJson(runner::VerificationFromJson(v)), v);
  runner::WriteOutputs(result, options.out_dir, "test");
  const std::string csv = testing::ReadText(options.out_dir + "/echo-verified.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(v["verified"].size()) + 1);
  EXPECT_EQ(csv.rfind("role,round,passed,on_verified_front,failure_reason,", 0), 0u);
  EXPECT_NE(csv.find("time:ride_m_s2"), std::string::npos);
  EXPECT_NE(csv.find("leaves no chamber volume"), std::string::npos);
}

TEST(VerifyFront, BadVerifyKeysAreUserErrorsNamingTheKey) {
  TempDir dir;
  const struct {
    std::string lines, key, message;
  } cases[] = {
      {"designs = \"every-2th\"\n", "verify.designs", "\"every-2nd\""},
      {"designs = \"every-0th\"\n", "verify.designs", "N >= 1"},
      {"designs = \"all\"\n", "verify.designs", "\"every-Nth\""},
      {"paired_seeds = 1\n", "verify.paired_seeds", "true or false"},
      {"paired_set = { \"actuator.dynamics\" = \"ideal\" }\n", "verify.paired_set",
       "paired_seeds = true"},
      {"paired_seeds = true\npaired_set = { \"track.seed\" = 3 }\n", "verify.paired_set",
       "echo-linear"},
      {"duration_min = 0.0\n", "verify.duration_min", "> 0"},
      {"ride_tolerance = -0.1\n", "verify.ride_tolerance", ">= 0"},
      {"ride_metrics = [\"seed_used\"]\n", "verify.ride_metrics", "not reported by both"},
      {"max_contact_rate_per_min = -1.0\n", "verify.max_contact_rate_per_min", ">= 0"},
      {"refine_rounds = 2\n", "verify.refine_rounds", "refine = true"},
      {"refine = true\nrefine_rounds = 0\n", "verify.refine_rounds", "1 to 50"},
      {"refine = true\nrefine_evaluations = 10\n", "verify.refine_evaluations",
       "one population (20"},
      {"refines = true\n", "verify.refines", "unknown"},
  };
  for (const auto& c : cases)
    testing::ExpectStudyError(EchoStudy(dir, c.lines), "echo.toml", c.key, c.message);
  // The oscillator model has no track record and no actuator.
  dir.Write("heavy.toml", "[study]\nmodel = \"oscillator\"\n[oscillator]\nmass = 1500.0\n");
  const std::string pareto = testing::OscillatorPareto("nsga2", "", "");
  const std::string optimize = testing::OscillatorOptimize("", 10.0, 1, 50);
  const struct {
    std::string study, key, message;
  } oscillator[] = {
      {pareto + "[verify]\nmodel = \"heavy.toml\"\nduration_min = 5.0\n", "verify.duration_min",
       "no track record"},
      {pareto + "[verify]\nmodel = \"heavy.toml\"\npaired_seeds = true\n", "verify.paired_seeds",
       "actuator.dynamics"},
      {pareto + "[verify]\nmodel = \"heavy.toml\"\nmax_contact_rate_per_min = 1.0\n",
       "verify.max_contact_rate_per_min", "does not count bump-stop contacts"},
      {pareto + "[verify]\nmodel = \"heavy.toml\"\nrefine = true\n", "verify.refine",
       "reference_point"},
      {optimize + "[verify]\nmodel = \"heavy.toml\"\nrefine = true\n", "verify.refine",
       "pareto study"},
  };
  for (const auto& c : oscillator) {
    testing::ExpectStudyError(testing::WriteOscillatorStudy(dir, "bad.toml", c.study), "bad.toml",
                              c.key, c.message);
  }
}

}  // namespace
}  // namespace railopt
