// `[step_check]` of optimize and pareto studies: before the search, a few
// designs spanning the variable box (its corners and centre) are evaluated at
// the study's time step and at half of it; when a checked metric differs by
// more than the stated bound anywhere, the study's step is too coarse for its
// box and the study stops with an error naming the design, before anything is
// recorded. The contract is in docs/optimization.md.
//
//   [step_check]
//   key = "sim.dt"                 # the model's time-step key
//   max_error_pct = 2.0            # bound on |m(dt) - m(dt/2)| / |m(dt/2)|
//   metrics = ["avg_flow_lbm_s"]   # default: the objectives and constraints
#pragma once

#include <toml++/toml.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <railopt/runner/design/design_study.h>

namespace railopt::runner {

struct StepCheckSpec {
  std::string key;
  double max_error_pct = 0.0;
  std::vector<std::string> metrics;
};

// nullopt without [step_check]; UserError naming the key for a step key the
// model lacks or that is not a positive real, an unknown metric, a bound <= 0.
std::optional<StepCheckSpec> ParseStepCheck(const std::string& path, const toml::table& root,
                                            const DesignStudy& design);

struct StepCheckRow {
  std::vector<std::pair<std::string, double>> inputs;  // the design, in its units
  std::string metric;
  double at_step = 0.0;       // the metric at the study's step
  double at_half_step = 0.0;  // and at half of it
  double error_pct = 0.0;     // |at_step - at_half_step| / |at_half_step|, in %
};

struct StepCheckResult {
  std::string key;
  double step = 0.0;
  double max_error_pct = 0.0;
  size_t designs = 0;         // designs checked
  size_t failed_designs = 0;  // failed at either step (a failed point, not a step error)
  std::vector<StepCheckRow> rows;
  const StepCheckRow* worst() const;  // the largest error; nullptr without rows
  bool passed() const;
};

// The box's corners (all 2^n for n <= 6 variables, else the two ends of each
// axis) and its centre, as unit-box points.
std::vector<std::vector<double>> StepCheckDesigns(size_t variables);

// `resolved`: the design study's model with its [study] set and --set applied
// (the one the search uses); it is cloned, not changed.
StepCheckResult RunStepCheck(const StepCheckSpec& spec, const DesignStudy& design,
                             const ResolvedModel& resolved, int threads);

// Throws UserError at [step_check] when the check failed, naming the worst
// design, metric and error.
void RequirePassed(const std::string& path, const StepCheckResult& result);

nlohmann::json ToJson(const StepCheckResult& result);

// The check of a study that has one, before its search: the result's JSON for
// the summary (null without [step_check]); UserError when it failed.
nlohmann::json CheckStudyStep(const std::optional<StepCheckSpec>& spec, const DesignStudy& design,
                              const ResolvedModel& resolved, int threads);

}  // namespace railopt::runner
