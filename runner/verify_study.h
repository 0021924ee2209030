// `[verify]` of optimize and pareto studies: after the search, the chosen
// designs are evaluated on a second model study (a costlier or more detailed
// model), as one batch through the batch evaluator, and both models' numbers
// are reported side by side. The contract is in docs/optimization.md.
//
//   [verify]
//   model = "vehicle-time.toml"   # a model study, relative to the study file
//   designs = "best"              # "best" | "knee" (pareto) | "front"
#pragma once

#include <toml++/toml.h>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/optim/pareto.h>
#include <railopt/optim/problem.h>
#include <railopt/runner/design_study.h>
#include <railopt/runner/study_file.h>
#include <railopt/runner/verification.h>

namespace railopt::runner {

struct VerifySpec {
  enum class Designs { kBest, kKnee, kFront };
  std::string model_file;  // [verify] model as written
  ModelStudy model_study;
  // The design study's [study] set and --set, less the keys the verify model
  // does not have (those are in skipped_keys).
  std::vector<Assignment> set;
  std::vector<std::string> skipped_keys;
  Designs designs = Designs::kBest;
  std::string designs_text;  // as written
};

// [verify] of a study file, checked against the design study: nullopt without
// it. `has_front`: a pareto study (designs = "knee" needs a front). Throws
// UserError naming the file and key for a bad value, a verify model that
// cannot be read, or a design variable the verify model does not have.
std::optional<VerifySpec> ParseVerify(const std::string& path, const toml::table& root,
                                      const DesignStudy& design, bool has_front);
// For the kinds without a search to verify: UserError at [verify] if present.
void RejectVerify(const std::string& path, const toml::table& root, std::string_view kind);

// A design the search found: its role, its unit-box point and its evaluation
// on the search model.
struct DesignToVerify {
  std::string role;
  std::vector<double> point;
  optim::FitnessResult search;
};

// The designs of a feasible Pareto front that `designs` asks for: each
// objective's best ("best <metric>", one design once), the knee
// (optim::KneeIndex) or every design ("front-NNN", the names of the front's
// cases). None for an infeasible front.
std::vector<DesignToVerify> FrontDesignsToVerify(const optim::ParetoFront& front,
                                                 const std::vector<std::string>& objectives,
                                                 VerifySpec::Designs designs);

// Evaluates `designs` on the verify model and sets result->verification; with
// a recorder, stores it as the state "verification" (a failure to store is
// result->recorder_error). Nothing is evaluated when the search was stopped.
// A resumed study takes the designs its record already verified from there.
// The remaining wall-time budget and the stop request apply; a budget spent
// here marks the study's monitor. `empty_note` says why `designs` is empty.
void VerifyDesigns(const VerifySpec& spec, const DesignStudy& design,
                   const std::vector<DesignToVerify>& designs, const std::string& empty_note,
                   const RunOptions& options, StudyRecording* recording, StudyResult* result);

}  // namespace railopt::runner
