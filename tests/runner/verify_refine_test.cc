// [verify] refine: multi-fidelity refinement of a pareto study on the
// analytic oscillator, verified on a heavier one (the natural frequency and
// damping ratio scale by sqrt(1200 / 1500) exactly; the displacement does not
// depend on the mass), its convergence, and resume from the record of a
// finished and of a half-done refinement.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_files.h"
#include <railopt/runner/design/verification.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt {
namespace {

using runner::RunOptions;
using runner::RunStudy;
using testing::TempDir;

std::string RefinedStudy(const TempDir& dir, int rounds) {
  dir.Write("heavy.toml", "[study]\nmodel = \"oscillator\"\n[oscillator]\nmass = 1500.0\n");
  return testing::WriteOscillatorStudy(
      dir, "refine.toml",
      testing::OscillatorPareto("nsga2", "reference_point = [0.2, 2.0]\n", "") +
          "[verify]\nmodel = \"heavy.toml\"\ndesigns = \"every-2nd\"\nrefine = true\n"
          "refine_rounds = " +
          std::to_string(rounds) + "\nrefine_evaluations = 200\n");
}

RunOptions RefineOptions(const TempDir& dir) {
  RunOptions options;
  options.show_progress = false;
  options.threads = 2;
  options.out_dir = dir.path() + "/out";
  return options;
}

TEST(VerifyRefine, CorrectsTheSearchByTheVerifiedRatiosAndSettles) {
  TempDir dir;
  const runner::StudyResult result = RunStudy(RefinedStudy(dir, 6), RefineOptions(dir));
  ASSERT_TRUE(VerificationOf(result));
  const auto& v = *VerificationOf(result);
  ASSERT_TRUE(v.refined);
  const auto& r = v.refinement;
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_EQ(r.termination, "converged");
  ASSERT_GE(r.rounds.size(), 2u);
  EXPECT_LE(r.rounds.size(), 7u);
  EXPECT_LT(r.rounds.back().relative_change, 0.01);
  // The stopping rule: no earlier round settled.
  for (size_t k = 1; k + 1 < r.rounds.size(); ++k)
    EXPECT_GE(r.rounds[k].relative_change, 0.01) << k;
  EXPECT_EQ(r.rounds[0].search_evaluations, 400);
  for (size_t k = 1; k < r.rounds.size(); ++k) {
    EXPECT_EQ(r.rounds[k].search_evaluations, 200) << "refine_evaluations per round";
    EXPECT_FALSE(r.rounds[k].surfaces.empty());
  }
  // A later round's claims carry the verified ratio: the natural frequency
  // scales by sqrt(1200 / 1500) everywhere, so its surface is that constant
  // and the corrected claim is the heavy oscillator's own figure (1e-9: the
  // log and exp of the ratio).
  int later = 0;
  for (const auto& d : v.verified) {
    if (d.round == 0) continue;
    ++later;
    EXPECT_EQ(d.role.rfind("round-" + std::to_string(d.round) + " front-", 0), 0u) << d.role;
    const double corrected = d.search.Get("natural_frequency_hz.corrected");
    EXPECT_NEAR(corrected / d.verify.metrics.Get("natural_frequency_hz"), 1.0, 1e-9) << d.role;
    EXPECT_TRUE(d.passed) << d.failure_reason;
  }
  EXPECT_GT(later, 0);
  // The summary counts every round's search.
  long total = 0;
  for (const auto& round : r.rounds) total += round.search_evaluations;
  EXPECT_EQ((*result.summary)["evaluations"].get<long>(), total);
  EXPECT_NE(runner::HumanReport(result).find("refinement: converged"), std::string::npos);
}

TEST(VerifyRefine, StopsWhenARoundsFrontHoldsNoFeasibleDesign) {
  TempDir dir;
  dir.Write("heavy.toml", "[study]\nmodel = \"oscillator\"\n[oscillator]\nmass = 1500.0\n");
  // A damping ratio below zero: no design of the box is feasible.
  std::string study = testing::OscillatorPareto("nsga2", "reference_point = [0.2, 2.0]\n", "") +
                      "[verify]\nmodel = \"heavy.toml\"\nrefine = true\nrefine_rounds = 3\n";
  study.replace(study.find("max = 0.3"), 9, "max = -1.0");
  const std::string path = testing::WriteOscillatorStudy(dir, "none.toml", study);
  const runner::StudyResult result = RunStudy(path, RefineOptions(dir));
  ASSERT_TRUE(VerificationOf(result));
  const auto& v = *VerificationOf(result);
  EXPECT_EQ(v.refinement.termination, "no-feasible-front");
  EXPECT_TRUE(v.verified.empty());
  EXPECT_NE(v.note.find("no feasible design"), std::string::npos) << v.note;
}

// What a resumed refinement must reproduce: the cases and every verified
// design with its outcome and the rounds' hypervolumes.
void ExpectSameRefinement(const nlohmann::json& reference, const nlohmann::json& resumed) {
  EXPECT_EQ(resumed["cases"], reference["cases"]);
  EXPECT_EQ(resumed["verification"]["verified"], reference["verification"]["verified"]);
  const auto& a = reference["verification"]["refinement"]["rounds"];
  const auto& b = resumed["verification"]["refinement"]["rounds"];
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k]["verified_hypervolume"], b[k]["verified_hypervolume"]) << k;
    EXPECT_EQ(a[k]["search_hypervolume"], b[k]["search_hypervolume"]) << k;
    EXPECT_EQ(a[k]["surfaces"], b[k]["surfaces"]) << k;
  }
  EXPECT_EQ(resumed["verification"]["refinement"]["termination"],
            reference["verification"]["refinement"]["termination"]);
}

TEST(VerifyRefine, ResumeReplaysAFinishedRefinementAndContinuesAHalfDoneOne) {
  TempDir dir;
  const std::string path = RefinedStudy(dir, 6);
  RunOptions options = RefineOptions(dir);
  const nlohmann::json reference = runner::ToJson(RunStudy(path, options));
  ASSERT_GE(reference["verification"]["refinement"]["rounds"].size(), 3u);
  options.resume = true;
  const nlohmann::json replayed = runner::ToJson(RunStudy(path, options));
  ExpectSameRefinement(reference, replayed);
  EXPECT_EQ(replayed["verification"]["evaluated"], 0) << "every verification from the record";
  // A design asked for twice is recorded once and replayed twice.
  EXPECT_GE(replayed["summary"]["replayed_evaluations"].get<long>(),
            runner::CaseReader::Open(options.out_dir)->Count());
  EXPECT_EQ(replayed["summary"]["evaluations"], reference["summary"]["evaluations"]);

  // A run killed after round 0 recorded only round 0's verification: resume
  // replays every search from the cases and verifies the later rounds again.
  nlohmann::json half = reference["verification"];
  nlohmann::json round_zero = nlohmann::json::array();
  for (const auto& d : half["verified"]) {
    if (d["round"] == 0) round_zero.push_back(d);
  }
  half["verified"] = round_zero;
  half["refinement"]["rounds"] = nlohmann::json::array({half["refinement"]["rounds"][0]});
  runner::CaseRecorder::OpenForResume(options.out_dir)->SetState("verification", half.dump());
  const nlohmann::json continued = runner::ToJson(RunStudy(path, options));
  ExpectSameRefinement(reference, continued);
  EXPECT_GT(continued["verification"]["evaluated"].get<long>(), 0);
  // Round 0's designs (and any later design at one of their points) replayed.
  EXPECT_GE(continued["verification"]["replayed"].get<long>(),
            static_cast<long>(round_zero.size()));
}

}  // namespace
}  // namespace railopt
