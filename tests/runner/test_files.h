// Writes small study files into a fresh temporary folder for one test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <railopt/core/error.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/run.h>

namespace railopt::testing {

// The metadata of a case database written by a test (no study behind it).
inline runner::RecorderMetadata TestRecorderMetadata() {
  runner::RecorderMetadata m;
  m.study_path = "/tmp/x.toml";
  m.study_text = "text";
  m.study_hash = runner::ContentHash("text");
  m.code_version = "test";
  m.kind = "sweep";
  m.seed = 7;
  return m;
}

// The message of the UserError that running the study file at `path` throws
// ("" when it runs).
inline std::string StudyErrorOf(const std::string& path) {
  try {
    runner::RunOptions options;
    options.show_progress = false;
    runner::RunStudy(path, options);
  } catch (const UserError& error) {
    return error.what();
  }
  return "";
}

// Running the study file at `path` throws a one-line UserError naming `file`,
// the key `key` and saying `message`.
inline void ExpectStudyError(const std::string& path, const std::string& file,
                             const std::string& key, const std::string& message) {
  const std::string what = StudyErrorOf(path);
  ASSERT_FALSE(what.empty()) << "no error for " << key;
  EXPECT_NE(what.find(file), std::string::npos) << what;
  EXPECT_NE(what.find("key '" + key + "'"), std::string::npos) << what;
  EXPECT_NE(what.find(message), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
}

class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("railopt-test-" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string Write(const std::string& name, const std::string& content) const {
    const auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << content;
    return file.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// The whole text of a file ("" when it cannot be read).
inline std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

inline const char* kOscillatorStudy = R"(# a test study
[study]
model = "oscillator"
name = "osc"

[oscillator]
mass = 1200.0
stiffness = 2500.0
damping = 200.0

[excitation]
force_psd = 1.0e4
)";

// A COBYLA optimization of osc.toml's damping from `lower` to `upper` (TOML
// numbers): the least `objective` (scale 0.1) with `constraint` at most 0.2.
// `heading` precedes the [study] table, `set` (a line, or "") ends it.
inline std::string OscillatorCobyla(const std::string& heading, const std::string& set,
                                    const std::string& lower, const std::string& upper,
                                    const std::string& objective, const std::string& constraint,
                                    int starts, int max_evaluations) {
  // A stream, not a chain of operator+: GCC 12 warns (-Wrestrict) on the
  // latter inlined into a static initializer.
  std::ostringstream text;
  text << heading << "[study]\nkind = \"optimize\"\nmodel = \"osc.toml\"\n"
       << set << "[[variables]]\nkey = \"oscillator.damping\"\nlower = " << lower
       << "\nupper = " << upper << "\n[objective]\nterms = [{ metric = \"" << objective
       << "\", weight = 1.0, scale = 0.1 }]\n[[constraints]]\nmetric = \"" << constraint
       << "\"\nmax = 0.2\n[optimizer]\nalgorithm = \"nlopt:LN_COBYLA\"\nstarts = " << starts
       << "\nseed = 1\nmax_evaluations = " << max_evaluations << "\n";
  return text.str();
}

// An optimize study of osc.toml's damping at a stiffness of 2500 lbf/ft: the
// least rms velocity with a damping ratio of at most 0.2, by COBYLA. `heading`
// precedes the [study] table (a comment line).
inline std::string OscillatorOptimize(const std::string& heading, double damping_lower, int starts,
                                      int max_evaluations) {
  std::ostringstream lower;
  lower << std::showpoint << damping_lower;
  return OscillatorCobyla(heading, "set = { \"oscillator.stiffness\" = 2500.0 }\n", lower.str(),
                          "2000.0", "rms_velocity_in_s", "damping_ratio", starts, max_evaluations);
}

// Over `scenarios`: the least `objective` with `constraint` at most 0.2, the
// damping from 50 to 400 lbf-s/in (with max(rms_velocity_in_s) and
// max(damping_ratio) over kOscillatorMassScenarios optim's scenarios_test
// derives the optimum, 141.42 lbf-s/in).
inline std::string OscillatorRobustDamping(const std::string& objective,
                                           const std::string& constraint,
                                           const std::string& scenarios, int starts = 2) {
  return OscillatorCobyla("", "", "50.0", "400.0", objective, constraint, starts, 300) + scenarios;
}

// The [study] table and damping variable (-50 to 400 lbf-s/ft, `levels`
// points) of a grid sweep of osc.toml.
inline std::string OscillatorDampingGrid(int levels) {
  return std::string(
             "[study]\nkind = \"sweep\"\nmodel = \"osc.toml\"\n[[variables]]\nkey = "
             "\"oscillator.damping\"\nlower = -50.0\nupper = 400.0\nlevels = ") +
         std::to_string(levels) + "\n";
}

// A grid sweep of osc.toml's damping (-50 to 400 lbf-s/ft) and stiffness (1000
// to 4000 lbf/ft) at the given numbers of levels.
inline std::string OscillatorGridSweep(int damping_levels, int stiffness_levels) {
  return OscillatorDampingGrid(damping_levels) +
         "[[variables]]\nkey = \"oscillator.stiffness\"\nlower = 1000.0\nupper = 4000.0\nlevels "
         "= " +
         std::to_string(stiffness_levels) + "\n[sweep]\nmethod = \"grid\"\n";
}

// A two-objective pareto study of osc.toml's stiffness and damping: stiffer is
// less displacement but a higher natural frequency, a real front. `objectives`
// and `optimizer` are extra lines of those tables.
inline std::string OscillatorPareto(const std::string& method, const std::string& objectives,
                                    const std::string& optimizer) {
  return R"([study]
kind = "pareto"
model = "osc.toml"
[[variables]]
key = "oscillator.stiffness"
lower = 500.0
upper = 8000.0
[[variables]]
key = "oscillator.damping"
lower = 50.0
upper = 400.0
[objectives]
metrics = ["rms_displacement_in", "natural_frequency_hz"]
)" + objectives +
         R"([[constraints]]
metric = "damping_ratio"
max = 0.3
[optimizer]
method = ")" +
         method + R"("
population = 20
max_evaluations = 400
seed = 3
)" + optimizer;
}

// Two operating scenarios of osc.toml: a light car and a heavy one (its mass
// as "NUMBER UNIT", weight 3).
inline const char* kOscillatorMassScenarios = R"(
[[scenarios]]
name = "light"
set = { "oscillator.mass" = 600.0 }
[[scenarios]]
name = "heavy"
set = { "oscillator.mass" = "2400 slug" }
weight = 3.0
)";

// Writes the oscillator model study as osc.toml and `text` as `name` beside
// it (a study that varies or reproduces osc.toml); returns the study's path.
inline std::string WriteOscillatorStudy(const TempDir& dir, const std::string& name,
                                        const std::string& text) {
  dir.Write("osc.toml", kOscillatorStudy);
  return dir.Write(name, text);
}

}  // namespace railopt::testing
