#include <railopt/runner/study/study_file.h>

#include <gtest/gtest.h>

#include <cmath>

#include "test_files.h"
#include <railopt/runner/kinds/reproduce/reproduction_markdown.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::TempDir;
using railopt::testing::WriteOscillatorStudy;

// Runs `body` and returns the UserError message it throws ("" if none).
template <typename F>
std::string ErrorOf(F body) {
  try {
    body();
  } catch (const UserError& error) {
    return error.what();
  }
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(StudyFile, ResolvesValuesAndRemembersTheirLine) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto resolved = Resolve(LoadModelStudy(path), {});
  EXPECT_DOUBLE_EQ(resolved.parameters.Real("oscillator.stiffness"), 2500.0);
  EXPECT_EQ(resolved.parameters.Source("oscillator.stiffness").line, 8);
  EXPECT_EQ(resolved.parameters.Source("oscillator.stiffness").file, path);
}

TEST(StudyFile, UnknownKeyNamesFileLineAndKey) {
  TempDir dir;
  const auto path =
      dir.Write("osc.toml", Replace(kOscillatorStudy, "damping = 200.0", "dampng = 200.0"));
  const std::string error = ErrorOf([&] { Resolve(LoadModelStudy(path), {}); });
  EXPECT_NE(error.find(path + ":9: key 'oscillator.dampng': unknown key"), std::string::npos)
      << error;
}

TEST(StudyFile, WrongTypeIsRejected) {
  TempDir dir;
  const auto path =
      dir.Write("osc.toml", Replace(kOscillatorStudy, "stiffness = 2500.0", "stiffness = true"));
  const std::string error = ErrorOf([&] { Resolve(LoadModelStudy(path), {}); });
  EXPECT_NE(error.find(":8: key 'oscillator.stiffness': expected a number"), std::string::npos)
      << error;
}

TEST(StudyFile, NegativeOrZeroMassIsRejectedWithTheValidRange) {
  TempDir dir;
  for (const std::string bad : {"-1200.0", "0.0"}) {
    const auto path =
        dir.Write("osc.toml", Replace(kOscillatorStudy, "mass = 1200.0", "mass = " + bad));
    const std::string error = ErrorOf([&] { Resolve(LoadModelStudy(path), {}); });
    EXPECT_NE(error.find(":7: key 'oscillator.mass': "), std::string::npos) << error;
    EXPECT_NE(error.find("out of range: expected a number > 0 slug"), std::string::npos) << error;
  }
}

TEST(StudyFile, NanIsRejected) {
  TempDir dir;
  const auto path =
      dir.Write("osc.toml", Replace(kOscillatorStudy, "stiffness = 2500.0", "stiffness = nan"));
  const std::string error = ErrorOf([&] { Resolve(LoadModelStudy(path), {}); });
  EXPECT_NE(error.find(":8: key 'oscillator.stiffness': value must be finite"), std::string::npos)
      << error;
}

TEST(StudyFile, SyntaxErrorNamesTheLine) {
  TempDir dir;
  const auto path =
      dir.Write("osc.toml", Replace(kOscillatorStudy, "stiffness = 2500.0", "stiffness = = 1"));
  const std::string error = ErrorOf([&] { LoadModelStudy(path); });
  EXPECT_NE(error.find(path + ":8: TOML syntax error"), std::string::npos) << error;
}

TEST(StudyFile, StringWithAUnitIsConverted) {
  TempDir dir;
  const auto path = dir.Write(
      "osc.toml", Replace(kOscillatorStudy, "stiffness = 2500.0", "stiffness = \"30000 lb/ft\""));
  const auto resolved = Resolve(LoadModelStudy(path), {});
  EXPECT_NEAR(resolved.parameters.Real("oscillator.stiffness"), 2500.0, 1e-9);
}

TEST(StudyFile, WrongUnitIsRejected) {
  TempDir dir;
  const auto path =
      dir.Write("osc.toml", Replace(kOscillatorStudy, "mass = 1200.0", "mass = \"1200 lb/in\""));
  const std::string error = ErrorOf([&] { Resolve(LoadModelStudy(path), {}); });
  EXPECT_NE(error.find(":7: key 'oscillator.mass': unit 'lb/in'"), std::string::npos) << error;
  EXPECT_NE(error.find("cannot be converted to 'slug'"), std::string::npos) << error;
}

TEST(StudyFile, IncludedDataFileLoadsFirstAndTheStudyWins) {
  TempDir dir;
  dir.Write("data/base.toml",
            "[data]\nsource = \"test\"\n[oscillator]\nmass = 600.0\nstiffness = 1000.0\n");
  const auto path = dir.Write(
      "osc.toml", Replace(kOscillatorStudy, "name = \"osc\"", "include = [\"data/base.toml\"]"));
  const auto resolved = Resolve(LoadModelStudy(path), {});
  EXPECT_DOUBLE_EQ(resolved.parameters.Real("oscillator.mass"), 1200.0);
  EXPECT_EQ(resolved.parameters.Source("oscillator.mass").file, path);
}

TEST(StudyFile, OverridesParseTomlValuesAndBareWords) {
  EXPECT_EQ(std::get<double>(ParseOverride("a.b=0.0003").value), 0.0003);
  EXPECT_EQ(std::get<std::int64_t>(ParseOverride("a.b=3").value), 3);
  EXPECT_EQ(std::get<bool>(ParseOverride("a.b=true").value), true);
  EXPECT_EQ(std::get<std::string>(ParseOverride("a.b=ideal").value), "ideal");
  EXPECT_EQ(std::get<std::string>(ParseOverride("a.b=\"dysys-rk4\"").value), "dysys-rk4");
  EXPECT_EQ(std::get<std::string>(ParseOverride("a.b=2 ft").value), "2 ft");
  EXPECT_NE(ErrorOf([] { ParseOverride("novalue"); }).find("expected KEY=VALUE"),
            std::string::npos);
}

TEST(StudyFile, OverrideWinsAndIsChecked) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto resolved = Resolve(LoadModelStudy(path), {ParseOverride("oscillator.damping=400")});
  EXPECT_DOUBLE_EQ(resolved.parameters.Real("oscillator.damping"), 400.0);
  const std::string error =
      ErrorOf([&] { Resolve(LoadModelStudy(path), {ParseOverride("oscillator.mass=-3")}); });
  EXPECT_NE(error.find("--set oscillator.mass=-3"), std::string::npos) << error;
}

TEST(Run, EvaluateMatchesTheClosedForm) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto result = RunStudy(path, {});
  ASSERT_EQ(result.cases.size(), 1u);
  ASSERT_TRUE(result.cases[0].evaluation.ok());
  // rms x = sqrt(G / (4 k c)) = sqrt(1e4 / (4 * 2500 * 200)) in.
  EXPECT_NEAR(result.cases[0].evaluation.metrics.Get("rms_displacement_in"),
              std::sqrt(1.0e4 / (4.0 * 2500.0 * 200.0)), 1e-12);
  const auto json = ToJson(result);
  EXPECT_EQ(json["cases"][0]["name"], "osc");
  EXPECT_EQ(json["cases"][0]["inputs"]["oscillator.mass"], 1200.0);
}

TEST(Run, ReproduceStudyComparesWithStatedTolerance) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "repro.toml", R"([study]
kind = "reproduce"
title = "test"
[[cases]]
name = "base"
model = "osc.toml"
set = { "oscillator.damping" = 200.0 }
expect = [
  { metric = "rms_displacement_in", thesis = 0.070711, tolerance_pct = 0.01, source = "closed form", reason = "exact" },
  { metric = "natural_frequency_hz", thesis = 1.0, tolerance_pct = 1.0, source = "made up", reason = "shows a failing row" },
  { metric = "damping_ratio", thesis = 9.0, tolerance_pct = 1.0, source = "made up", reason = "known contradiction", reproduced = false },
]
)");
  const auto result = RunStudy(path, {});
  ASSERT_EQ(ReproductionOf(result)->expectations.size(), 3u);
  EXPECT_TRUE(ReproductionOf(result)->expectations[0].within());
  EXPECT_FALSE(ReproductionOf(result)->expectations[1].within());
  EXPECT_FALSE(ReproductionOf(result)->expectations[2].asserted);
  EXPECT_FALSE(result.success()) << "the failing asserted row must fail the study";
  const std::string markdown = ReproductionMarkdown(result, *ReproductionOf(result), "test");
  EXPECT_NE(markdown.find("**3 distinct thesis figures: 1 reproduced within tolerance, 1 not "
                          "reproduced (each with a tested explanation), 0 not attempted, 1 "
                          "OUTSIDE tolerance"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("not reproduced"), std::string::npos);
}

// rms x = sqrt(G / (4 k c)): four times the damping halves it, so the ratio is
// 0.5 and the reduction 50 %.
constexpr const char* kFigureStudy = R"([study]
kind = "reproduce"
[[cases]]
name = "base"
model = "osc.toml"
set = { "oscillator.damping" = 200.0 }
expect = [
  { metric = "rms_displacement_in", thesis = 0.070711, tolerance_pct = 0.01, source = "T1", reason = "exact", figure = "x200" },
]
[[cases]]
name = "damped"
model = "osc.toml"
set = { "oscillator.damping" = 800.0 }
expect = [
  { metric = "rms_displacement_in", thesis = 0.5, tolerance_pct = 0.01, source = "T1", reason = "exact", ratio_to = "base" },
  { metric = "rms_displacement_in", thesis = 50.0, tolerance_pct = 0.01, source = "T1", reason = "exact", reduction_from = "base", class = "derived" },
  { metric = "rms_displacement_in", thesis = 0.0354, tolerance_pct = 0.5, source = "T2", reason = "3 digits", class = "identity" },
  { metric = "damping_ratio", thesis = 9.0, tolerance_pct = 1.0, source = "T3", reason = "tested", class = "diagnostic", reproduced = false },
]
[[cases]]
name = "again"
model = "osc.toml"
set = { "oscillator.damping" = 200.0 }
expect = [
  { metric = "rms_displacement_in", thesis = 0.0707, tolerance_pct = 0.1, source = "T5", reason = "same run printed again", figure = "x200" },
]
[[not_attempted]]
source = "Fig 9"
figure = "a curve"
reason = "not digitized"
)";

TEST(Run, ReproduceCountsEachFigureOnceAndComparesAcrossCases) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "repro.toml", kFigureStudy);
  const auto result = RunStudy(path, {});
  ASSERT_EQ(ReproductionOf(result)->expectations.size(), 6u);
  EXPECT_NEAR(ReproductionOf(result)->expectations[1].computed, 0.5, 1e-12);
  EXPECT_NEAR(ReproductionOf(result)->expectations[2].computed, 50.0, 1e-10);
  EXPECT_TRUE(result.success());
  const std::string markdown = ReproductionMarkdown(result, *ReproductionOf(result), "test");
  // x200 (two rows) and the ratio are the thesis figures; the others apart.
  EXPECT_NE(markdown.find("**2 distinct thesis figures: 2 reproduced within tolerance, 0 not "
                          "reproduced (each with a tested explanation), 1 not attempted; listed "
                          "apart: 1 identities, 1 derived figures, 1 diagnostic rows**"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("## Diagnostics: hypotheses tested"), std::string::npos);
  EXPECT_NE(markdown.find("| Fig 9 | a curve | not digitized |"), std::string::npos);
  const auto json = ToJson(result);
  EXPECT_EQ(json["figures"]["distinct"], 2);
  EXPECT_EQ(json["expectations"][2]["class"], "derived");
  EXPECT_EQ(json["expectations"][0]["status"], "ok");
  EXPECT_EQ(json["expectations"][4]["status"], "does not match");
  EXPECT_EQ(json["expectations"][1]["reference_case"], "base");
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  return text.replace(text.find(from), from.size(), to);
}

TEST(Run, ReproduceRejectsABadReferenceAndAMixedFigure) {
  TempDir dir;
  auto error_of = [&](const std::string& name, const std::string& from, const std::string& to) {
    const std::string study = Replaced(kFigureStudy, from, to);
    return ErrorOf([&] { RunStudy(WriteOscillatorStudy(dir, name, study.c_str()), {}); });
  };
  std::string error = error_of("a.toml", "ratio_to = \"base\"", "ratio_to = \"nope\"");
  EXPECT_NE(error.find("reference case 'nope' is not a case of this study"), std::string::npos)
      << error;
  error = error_of("b.toml", "again\", figure", "again\", reproduced = false, figure");
  EXPECT_NE(error.find("figure 'x200'"), std::string::npos) << error;
  error = error_of("c.toml", "class = \"derived\"", "class = \"guess\"");
  EXPECT_NE(error.find("cases[1].expect[1].class"), std::string::npos) << error;
}

TEST(Run, ReproduceRejectsAnUnknownMetricBeforeEvaluating) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "repro.toml", R"([study]
kind = "reproduce"
[[cases]]
name = "base"
model = "osc.toml"
expect = [ { metric = "rms_accel_g", thesis = 1.0, tolerance_pct = 1.0, source = "x", reason = "y" } ]
)");
  const std::string error = ErrorOf([&] { RunStudy(path, {}); });
  EXPECT_NE(error.find("has no metric 'rms_accel_g'"), std::string::npos) << error;
}

TEST(Run, UnstableDesignIsAFailedCaseNotACrash) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  RunOptions options;
  options.overrides = {ParseOverride("oscillator.damping=-5")};
  const auto result = RunStudy(path, options);
  EXPECT_EQ(result.cases[0].evaluation.status, EvaluationStatus::kUnstable);
  EXPECT_FALSE(result.success());
}

}  // namespace
}  // namespace railopt::runner
