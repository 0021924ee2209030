// `[[scenarios]]` of the design studies (optimize, sweep, pareto): the
// operating scenarios every design is evaluated in (include/railopt/optim/scenarios.h), and
// the problem a design study searches, with or without them. The contract is
// in docs/scenarios.md.
//
//   [[scenarios]]
//   name = "worn-120"
//   set = { "operation.speed_mph" = 120.0, "vehicle.conicity" = 0.3 }
//   weight = 1.0
#pragma once

#include <toml++/toml.h>
#include <memory>
#include <string>
#include <vector>

#include <railopt/optim/goals.h>
#include <railopt/optim/problem.h>
#include <railopt/optim/scenarios.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

struct DesignStudy;

// The study's [[scenarios]] (none without them), each set checked against the
// model's schema and converted to the keys' units. UserError naming the file,
// line and key for an unknown key of a scenario table or of its set, a value
// the key refuses, a duplicate or malformed name, a design variable set by a
// scenario, more scenarios than the recorder can hold as columns, and
// [[scenarios]] beside [verify] or [step_check] (their designs and metrics are
// a single operating point's).
std::vector<optim::Scenario> ParseScenarios(const std::string& path, const toml::table& root,
                                            const ResolvedModel& resolved,
                                            const DesignStudy& design);

// The problem a design study searches with `goals`: a model problem over its
// design space or, with [[scenarios]], the problem over its scenarios
// (include/railopt/optim/scenario_problem.h). Goals with objective_metrics make it
// multi-objective (checked at `objectives_where`); goals without objective
// terms report metrics only. UserError for a metric the problem does not report.
std::unique_ptr<optim::Problem> MakeDesignProblem(const DesignStudy& design,
                                                  const ResolvedModel& resolved, optim::Goals goals,
                                                  int threads,
                                                  const SourceLocation& objectives_where = {});

}  // namespace railopt::runner
