// The verification of an optimize or pareto study's designs on a second model
// (`[verify]`, docs/optimization.md): for each design verified, its variables,
// the search model's metrics and the verify model's evaluation. Its JSON form
// is what the `--json` document, the case database (state "verification") and
// the report share; FromJson reads back what ToJson wrote.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include <railopt/model/model.h>

namespace railopt::runner {

struct VerifiedDesign {
  std::string role;           // "best", "knee", "best rms_x", "front-003"
  std::vector<double> point;  // the design in the unit box, exactly (the resume key)
  std::vector<std::pair<std::string, double>> inputs;  // design variables in their units
  Metrics search;                                      // the search model's metrics
  Evaluation verify;      // the verify model's status, reason and metrics
  bool evaluated = true;  // false: skipped on a stop request (not a failure)
};

struct Verification {
  std::string model_file;    // [verify] model as written
  std::string designs;       // [verify] designs: "best", "knee" or "front"
  std::string search_model;  // registered names of the two models
  std::string verify_model;
  // Keys of [study] set / --set the verify model does not have (not applied).
  std::vector<std::string> skipped_keys;
  // Why fewer designs than asked were verified (the search stopped, no
  // feasible design); empty otherwise.
  std::string note;
  std::vector<VerifiedDesign> verified;
  long evaluated = 0;  // verify-model evaluations computed in this run
  long replayed = 0;   // taken from the record of a resumed study
  long failed = 0;     // evaluated, and failed on the verify model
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

}  // namespace railopt::runner
