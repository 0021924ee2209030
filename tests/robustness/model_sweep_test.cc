// The numerical-robustness sweep (docs/robustness.md): Latin-hypercube
// designs over every key of a model's schema; each design either evaluates to
// finite metrics (and tables) or is a failed case with a reason. No NaN as a
// metric, no escaping exception, no abort, no hang. Seeded: a failure prints
// the design as `railopt run STUDY --set ...` and reproduces with it.
//
// Environment (for exploring; the defaults are the test):
//   RAILOPT_SWEEP_DESIGNS   designs per model (10000)
//   RAILOPT_SWEEP_SEED      seed (20240611)
//   RAILOPT_SWEEP_THREADS   worker threads (2)
//   RAILOPT_SWEEP_DECADES   envelope half-width of open-ended keys (3)
//   RAILOPT_SWEEP_SHOW      print the designs whose outcome reason contains this text
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>

#include "design_sampler.h"
#include "sweep_runner.h"
#include <railopt/runner/study/study_file.h>

namespace railopt::robustness {
namespace {

double EnvOr(const char* name, double fallback) {
  const char* text = std::getenv(name);
  return text != nullptr && *text != '\0' ? std::strtod(text, nullptr) : fallback;
}

struct ModelSweep {
  std::string study;  // relative to the source tree, as the reproduction line gives it
  SamplerOptions sampler;
  // Every value of this choice key must give ok designs (the coverage check).
  std::string coverage_key;
};

SamplerOptions BaseSampler() {
  SamplerOptions o;
  o.seed = static_cast<std::uint64_t>(EnvOr("RAILOPT_SWEEP_SEED", 20240611));
  o.envelope_decades = EnvOr("RAILOPT_SWEEP_DECADES", 3.0);
  return o;
}

// The frequency-domain car. Cost keys bounded: docs/robustness.md, "Cost keys".
ModelSweep VehicleSweep() {
  ModelSweep s;
  s.study = "studies/vehicle.toml";
  s.coverage_key = "actuator.dynamics";
  s.sampler = BaseSampler();
  s.sampler.paths = {
      {"track.file", RAILOPT_SOURCE_DIR "/tests/robustness/data/track-class6.csv"},
      {"actuator.file", RAILOPT_SOURCE_DIR "/tests/robustness/data/actuator-lag1-3hz.csv"}};
  return s;
}

// The pneumatic single mass. Cost keys bounded: docs/robustness.md, "Cost keys".
ModelSweep AirmassSweep() {
  ModelSweep s;
  s.study = "studies/airmass.toml";
  s.coverage_key = "actuator.mode";
  s.sampler = BaseSampler();
  // A fixed step costs duration / dt steps, the adaptive integrator up to
  // sim.max_steps attempts and duration / dt samples: the upper end of the
  // duration, the lower end of the step and the step budget are cut.
  s.sampler.cost_bounds = {{"sim.duration", {6.3e-3, 10.0, true}},
                           {"sim.dt", {1e-4, 0.5, true}},
                           {"sim.max_steps", {1.0, 1e5, true}}};
  return s;
}

using Group = std::tuple<std::string, std::string, std::string>;  // kind, status, reason

void PrintSummary(const ModelSweep& sweep, const std::vector<Design>& designs,
                  const std::vector<Outcome>& outcomes, double wall_s) {
  std::map<Group, int> groups;
  std::map<std::string, std::map<std::string, int>> coverage;  // choice -> kind -> count
  std::map<std::string, int> kinds;
  double busy = 0.0, slowest = 0.0;
  size_t slowest_design = 0;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    const Outcome& o = outcomes[i];
    const std::string kind = ToString(o.kind);
    ++kinds[kind];
    if (o.kind != Outcome::Kind::kOk)
      ++groups[{kind, ToString(o.status), ReasonTemplate(o.reason)}];
    for (const auto& [key, value] : designs[i])
      if (key == sweep.coverage_key) ++coverage[railopt::ToString(value)][kind];
    busy += o.seconds;
    if (o.seconds > slowest) slowest = o.seconds, slowest_design = i;
  }
  std::printf("\n## %s: %zu designs, wall %.1f s (%.1f s of evaluation)\n\n", sweep.study.c_str(),
              designs.size(), wall_s, busy);
  for (const auto& [kind, n] : kinds) std::printf("- %s: %d\n", kind.c_str(), n);
  if (!sweep.coverage_key.empty())
    std::printf("\n| %s | ok | failed | rejected | defect |\n|---|---|---|---|---|\n",
                sweep.coverage_key.c_str());
  for (auto& [choice, by] : coverage)
    std::printf("| %s | %d | %d | %d | %d |\n", choice.c_str(), by["ok"], by["failed"],
                by["rejected"], by["defect"]);
  std::vector<std::pair<int, Group>> sorted;
  for (const auto& [g, n] : groups) sorted.emplace_back(n, g);
  std::sort(sorted.rbegin(), sorted.rend());
  std::printf("\n| outcome | status | reason | designs |\n|---|---|---|---|\n");
  for (const auto& [n, g] : sorted)
    std::printf("| %s | %s | %s | %d |\n", std::get<0>(g).c_str(), std::get<1>(g).c_str(),
                std::get<2>(g).c_str(), n);
  if (const char* show = std::getenv("RAILOPT_SWEEP_SHOW"); show != nullptr && *show != '\0') {
    int shown = 0;
    for (size_t i = 0; i < outcomes.size() && shown < 5; ++i)
      if (outcomes[i].reason.find(show) != std::string::npos && ++shown)
        std::printf("\ndesign %zu: %s\n  railopt run %s %s\n", i, outcomes[i].reason.c_str(),
                    sweep.study.c_str(), SetArguments(designs[i]).c_str());
  }
  std::printf("\nslowest design %zu: %.2f s\n  railopt run %s %s\n", slowest_design, slowest,
              sweep.study.c_str(), SetArguments(designs[slowest_design]).c_str());
  std::fflush(stdout);
}

void RunAndCheck(const ModelSweep& sweep) {
  const auto count = static_cast<size_t>(EnvOr("RAILOPT_SWEEP_DESIGNS", 10000));
  const runner::ModelStudy study =
      runner::LoadModelStudy(std::string(RAILOPT_SOURCE_DIR) + "/" + sweep.study);
  const runner::ResolvedModel resolved = runner::Resolve(study, {});
  const std::vector<Design> designs = SampleDesigns(resolved.model->schema(), count, sweep.sampler);
  SweepOptions options;
  options.threads = static_cast<int>(EnvOr("RAILOPT_SWEEP_THREADS", 2));
  options.study = sweep.study;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Outcome> outcomes =
      RunSweep(*resolved.model, resolved.parameters, designs, options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintSummary(sweep, designs, outcomes, wall);

  int defects = 0;
  for (size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].kind != Outcome::Kind::kDefect) continue;
    if (++defects <= 20)
      ADD_FAILURE() << "design " << i << ": " << outcomes[i].reason << "\n  railopt run "
                    << sweep.study << " " << SetArguments(designs[i]);
  }
  EXPECT_EQ(defects, 0) << "designs with a defect (the first 20 are listed above)";
  // Coverage: every value of the coverage key reaches a finite evaluation.
  if (sweep.coverage_key.empty()) return;
  const ParameterSpec* spec = resolved.model->schema().Find(sweep.coverage_key);
  ASSERT_NE(spec, nullptr);
  for (const std::string& choice : spec->choices) {
    int ok = 0;
    for (size_t i = 0; i < designs.size(); ++i)
      for (const auto& [key, value] : designs[i])
        if (key == sweep.coverage_key && railopt::ToString(value) == choice &&
            outcomes[i].kind == Outcome::Kind::kOk)
          ++ok;
    EXPECT_GT(ok, 0) << sweep.coverage_key << " = " << choice << ": no design evaluated";
  }
}

// The whole of an open-ended key's double range is no sweep (a log-uniform
// draw over 600 decades is overflow everywhere); twelve decades each side of
// the default reach where products of several keys overflow.
constexpr double kWideDecades = 12.0;

TEST(RobustnessSweep, Vehicle) { RunAndCheck(VehicleSweep()); }

// The linearized pneumatic actuator accepts only a spool valve and no failure
// state: with uniform choices one design in twelve reaches it, so it has its
// own sweep with those choices held.
TEST(RobustnessSweep, VehicleLinearPneumatic) {
  ModelSweep s = VehicleSweep();
  s.sampler.fixed_choices = {
      {"actuator.dynamics", "pneumatic"}, {"valve.kind", "spool"}, {"failure", "none"}};
  s.coverage_key = "actuator.kind";
  RunAndCheck(s);
}

TEST(RobustnessSweep, VehicleWide) {
  ModelSweep s = VehicleSweep();
  s.sampler.envelope_decades = kWideDecades;
  s.coverage_key.clear();  // hardly any such car is stable: no coverage asked
  RunAndCheck(s);
}

TEST(RobustnessSweep, Airmass) { RunAndCheck(AirmassSweep()); }

// The nonlinear pneumatic simulation, the model's purpose, in every design.
TEST(RobustnessSweep, AirmassPneumatic) {
  ModelSweep s = AirmassSweep();
  s.sampler.fixed_choices = {{"actuator.mode", "pneumatic"}};
  s.coverage_key = "valve.kind";
  RunAndCheck(s);
}

TEST(RobustnessSweep, AirmassWide) {
  ModelSweep s = AirmassSweep();
  s.sampler.envelope_decades = kWideDecades;
  s.coverage_key.clear();
  RunAndCheck(s);
}

}  // namespace
}  // namespace railopt::robustness
