// The verification of an optimize or pareto study's designs on a second model
// (`[verify]`, docs/optimization.md): for each design verified, its variables,
// the search model's metrics, the verify model's evaluation (and, with paired
// seeds, both models' reference runs), the time-domain figures drawn from
// them, and whether the design passes. With `refine`, every round of the
// multi-fidelity refinement. Its JSON form is what the `--json` document, the
// case database (state "verification") and the report share; FromJson reads
// back what ToJson wrote.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {

struct VerifiedDesign {
  std::string role;           // "best", "knee", "best rms_x", "front-003", "round-2 front-003"
  int round = 0;              // refinement round whose search found it (0: the plain search)
  std::vector<double> point;  // the design in the unit box, exactly (the resume key)
  std::vector<std::pair<std::string, double>> inputs;  // design variables in their units
  // The search model's metrics; in a refinement round also NAME.corrected,
  // the figures the corrected search claimed.
  Metrics search;
  Evaluation verify;      // the verify model's status, reason and metrics
  bool evaluated = true;  // false: skipped on a stop request (not a failure)
  // paired_seeds: the verify model and the search model with [verify]
  // paired_set (the ideal actuator), the verify run on the same track seeds.
  bool paired = false;
  Evaluation paired_verify, paired_search;
  // The time-domain figures (docs/optimization.md, "Pass or fail"): the verify
  // model's metrics, each paired-corrected where the reference allows.
  Metrics time;
  double verified_duration_min = 0.0;  // of track, over the realizations (0: no record)
  double contact_rate_per_min = 0.0;   // bump-stop contacts, both trucks (NaN: not reported)
  // Rice's rate on the verify run's own stroke moments and its standard
  // error (NaN: the verify model does not report them).
  double contact_rate_estimate_per_min = 0.0;
  double contact_rate_estimate_std_error_per_min = 0.0;
  bool passed = false;
  std::string failure_reason;         // every failed rule's reason, "; "-separated
  std::vector<std::string> failures;  // the failed rules: "evaluation", "contact-rate", "ride"
  bool on_verified_front = false;     // passed, and no passing design dominates its figures

  // The value the search claimed for `metric`: NAME.corrected in a
  // refinement round, else the search model's own (NaN when neither).
  double Claim(const std::string& metric) const;
};

// One round of [verify] refine: the search (plain in round 0, corrected
// after), the verification of its designs, and the verified front so far.
struct RefinementRound {
  int round = 0;
  long search_evaluations = 0;         // the search model, this round (replayed included)
  long search_replayed = 0;            // of those, taken from the record
  long verify_evaluations = 0;         // the verify model (paired runs included), computed
  long verify_replayed = 0;            // ... and taken from the record
  long paired_search_evaluations = 0;  // the search model with paired_set, computed
  long designs = 0;                    // verified this round
  long passed = 0;
  double search_hypervolume = 0.0;    // the round's search front, as the search saw it
  double verified_hypervolume = 0.0;  // the verified front of every round so far
  double relative_change = 0.0;       // of verified_hypervolume from the round before (NaN: none)
  double wall_time_s = 0.0;
  // Each corrected metric's surface: samples, kernel width, leave-one-out
  // rms of the log ratio; fitted on the rounds before this one.
  struct Surface {
    std::string metric;
    long samples = 0;
    double gamma = 0.0, loo_rms = 0.0;
  };
  std::vector<Surface> surfaces;
};

struct Refinement {
  int max_rounds = 0;        // [verify] refine_rounds
  bool converged = false;    // the verified hypervolume moved < 1 % in the last round
  std::string termination;   // "converged", "max-rounds", "no-passing-design", a stop reason
  double wall_time_s = 0.0;  // search and verification of every round
  std::vector<RefinementRound> rounds;
};

struct Verification {
  std::string model_file;    // [verify] model as written
  std::string designs;       // [verify] designs: "best", "knee", "front", "every-5th"
  std::string search_model;  // registered names of the two models
  std::string verify_model;
  // Keys of [study] set / --set the verify model does not have (not applied).
  std::vector<std::string> skipped_keys;
  // Why fewer designs than asked were verified (the search stopped, no
  // feasible design); empty otherwise.
  std::string note;
  // The rules (docs/optimization.md, "Pass or fail").
  bool paired_seeds = false;
  double duration_min = 0.0;  // asked; 0: the verify model has no track record
  long realizations = 0;      // set on the verify model for it (0: not set)
  double ride_tolerance = 0.05;
  std::vector<std::string> ride_metrics;
  double max_contact_rate_per_min = 0.0;  // NaN: no contact limit
  std::string contact_limit_from;         // "verify.max_contact_rate_per_min" or the constraint
  std::vector<std::string> objectives;    // pareto: the objectives of the verified front
  std::vector<double> reference_point;    // pareto: its hypervolume's reference (may be empty)
  double verified_hypervolume = 0.0;      // NaN without a reference point
  std::vector<VerifiedDesign> verified;
  long evaluated = 0;  // verify-model evaluations computed in this run (paired ones included)
  long replayed = 0;   // taken from the record of a resumed study
  long failed = 0;     // evaluated, and failed on the verify model
  long passed = 0;     // designs that pass every rule
  bool refined = false;
  Refinement refinement;
};

// (verify - search) / |search|; NaN when either is not finite, 0 when both are
// 0, +-inf when only search is 0.
double RelativeDifference(double search, double verify);

// The metrics both models report, in the search model's order.
std::vector<std::string> SharedMetrics(const VerifiedDesign& design);

// Each design with its relative difference on the shared metrics; non-finite
// numbers as null.
nlohmann::json ToJson(const Verification& verification);
// Reads ToJson's document (a null or non-object document: an empty
// verification). Entries it does not know are ignored.
Verification VerificationFromJson(const nlohmann::json& json);

// The text summary: the rules, the refinement's rounds, then each design
// with both models' metrics, or (beyond four designs) the verified front one
// line per design and the designs that fail with their reasons.
void WriteVerificationText(const Verification& verification, std::ostream& out);

// The verified designs as CSV, one row per design: role, round, passed,
// on_verified_front, failure_reason, the variables, then the time-domain
// figures (time:NAME) and the search's claims (search:NAME) of the metrics
// both models report.
std::string VerificationCsv(const Verification& verification);

// A design study's verification as its kind result (StudyResult::kind_result):
// the JSON entry "verification", the text after the summary, and the file
// <study>-verified.csv.
class VerificationResult final : public KindResult {
 public:
  explicit VerificationResult(Verification v) : verification(std::move(v)) {}
  Verification verification;

  void AddJson(nlohmann::json& document) const override;
  void WriteSummaryText(std::ostream& out) const override;
  void WriteFiles(
      const StudyResult& result, const std::string& command,
      const std::function<void(const std::string&, const std::string&)>& write) const override;
};

// The verification of a design study's result; nullptr when it has none.
const Verification* VerificationOf(const StudyResult& result);
void SetVerification(StudyResult* result, Verification verification);

}  // namespace railopt::runner
