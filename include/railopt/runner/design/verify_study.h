// `[verify]` of optimize and pareto studies: after the search, the chosen
// designs are evaluated on a second model study (a costlier or more detailed
// model), as batches through the batch evaluator; each passes or fails by the
// rules of include/railopt/runner/design/verify_rules.h, and both models' numbers are reported side
// by side. The contract is in docs/optimization.md.
//
//   [verify]
//   model = "vehicle-time.toml"   # a model study, relative to the study file
//   designs = "front"             # "best" | "knee" (pareto) | "front" | "every-5th"
//   paired_seeds = true           # the ideal actuator on the same track seeds
//   duration_min = 10.0           # of track per design
//   ride_tolerance = 0.05
//   refine = true                 # pareto: multi-fidelity refinement
//   (include/railopt/runner/design/refinement.h)
#pragma once

#include <toml++/toml.h>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/optim/pareto.h>
#include <railopt/optim/problem.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/design/verification.h>
#include <railopt/runner/design/verify_rules.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

// A metric that refinement corrects, and the least search value of a design
// whose ratio its surface is fitted to: a tenth of the bound of a metric only
// constrained from above (far inside the bound, the ratio of two small numbers,
// e.g. two valve saturation fractions of 1e-4, says nothing about the
// constraint), else 0.
struct CorrectedMetric {
  std::string metric;
  double floor = 0.0;
};

struct VerifySpec {
  enum class Designs { kBest, kKnee, kFront, kEveryNth };
  std::string model_file;  // [verify] model as written
  ModelStudy model_study;
  // The design study's [study] set and --set, less the keys the verify model
  // does not have (those are in skipped_keys), then the track record's
  // realizations (verify.duration_min).
  std::vector<Assignment> set;
  std::vector<std::string> skipped_keys;
  Designs designs = Designs::kBest;
  size_t every = 1;          // every-Nth: N
  std::string designs_text;  // as written
  // paired_seeds: [verify] paired_set, applied after `set` on the verify model
  // and after the study's set on the search model.
  std::vector<Assignment> paired_set;
  double duration_min = 0.0;  // applied; 0: the verify model has no track record
  VerifyRules rules;
  // pareto: the objectives and the reference point of the verified front.
  std::vector<std::string> objectives;
  std::vector<double> reference_point;
  // refine: the search re-run with corrected metrics (include/railopt/runner/design/refinement.h).
  bool refine = false;
  int refine_rounds = 3;        // rounds after the plain search, at most
  long refine_evaluations = 0;  // search evaluations per round (0: the optimizer's budget)
  SourceLocation refine_where;  // where refine_evaluations is (or [verify])
  std::vector<CorrectedMetric> corrected;  // objectives and constraint metrics both report
};

// [verify] of a study file, checked against the design study: nullopt without
// it. `has_front`: a pareto study (designs = "knee" and refine need a front),
// with `reference_point` its [objectives] reference_point (refine needs one).
// Throws UserError naming the file and key for a bad value, a verify model
// that cannot be read, or a design variable the verify model does not have.
std::optional<VerifySpec> ParseVerify(const std::string& path, const toml::table& root,
                                      const DesignStudy& design, bool has_front,
                                      const std::vector<double>& reference_point = {});
// For the kinds without a search to verify: UserError at [verify] if present.
void RejectVerify(const std::string& path, const toml::table& root, std::string_view kind);

// A design the search found: its role, its unit-box point and its evaluation
// on the search model.
struct DesignToVerify {
  std::string role;
  std::vector<double> point;
  optim::FitnessResult search;
};

// The designs of a feasible Pareto front that `spec` asks for: each
// objective's best ("best <metric>", one design once), the knee
// (optim::KneeIndex), every design ("front-NNN", the names of the front's
// cases) or every N-th of them (front-000, front-00N, ...). None for an
// infeasible front.
std::vector<DesignToVerify> FrontDesignsToVerify(const optim::ParetoFront& front,
                                                 const std::vector<std::string>& objectives,
                                                 const VerifySpec& spec);

// The verified designs of one batch, with what was evaluated for them.
struct VerifyRound {
  std::vector<VerifiedDesign> designs;
  long evaluated = 0, replayed = 0, failed = 0;
  long paired_search_evaluated = 0;
  bool stopped = false;  // a stop request skipped some evaluations
};

// Evaluates `designs` on the verify model (and, with paired seeds, both
// reference runs, for the designs whose verify run succeeded) and judges each.
// Points recorded in `recorded` (a resumed study) are taken from there. The
// remaining wall-time budget and the stop request apply; a budget spent here
// marks the study's monitor. `round` names the refinement round.
VerifyRound EvaluateDesigns(const VerifySpec& spec, const DesignStudy& design,
                            const std::vector<DesignToVerify>& designs, int round,
                            const Verification& recorded, const RunOptions& options,
                            StudyRecording* recording);

// The verification of `spec` before anything is evaluated: the rules and the
// models' names.
Verification EmptyVerification(const VerifySpec& spec, const DesignStudy& design);

// The verification a resumed study recorded (state "verification"), or an
// empty one.
Verification RecordedVerification(const StudyRecording& recording);

// Stores `v` as the state "verification" (a failure to store is
// result->recorder_error).
void StoreVerification(const Verification& v, StudyRecording* recording, StudyResult* result);

// Evaluates `designs` on the verify model and sets result->verification; with
// a recorder, stores it as the state "verification". Nothing is evaluated when
// the search was stopped. A resumed study takes the designs its record already
// verified from there. `empty_note` says why `designs` is empty.
void VerifyDesigns(const VerifySpec& spec, const DesignStudy& design,
                   const std::vector<DesignToVerify>& designs, const std::string& empty_note,
                   const RunOptions& options, StudyRecording* recording, StudyResult* result);

}  // namespace railopt::runner
