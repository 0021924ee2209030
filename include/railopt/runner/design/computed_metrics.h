// The check, when a study is parsed, that what it reads as a number to
// optimize or limit is computed by its model's configuration
// (Model::ComputesMetric): a goal naming a metric that every evaluation would
// leave absent is refused (UserError, exit 2), naming the metric and the key
// that would compute it, rather than optimizing or bounding a constant.
#pragma once

#include <string>

#include <railopt/optim/goals.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

struct DesignStudy;

// The objective terms, the objectives minimized together (at
// `objectives_where`, key objectives.metrics) and the constraints of a design
// study, on the study's parameters; with [[scenarios]], NAME@SCENARIO on that
// scenario's and max/min/mean(NAME) on each scenario's. A name the model does
// not report is left to the problem's own check (optim/model_problem.h).
void RequireComputedGoals(const DesignStudy& design, const ResolvedModel& resolved,
                          const optim::Goals& goals, const SourceLocation& objectives_where = {});

// The first declared metric the model computes for these parameters (a
// sweep's stand-in objective: it has none of its own).
std::string FirstComputedMetric(const ResolvedModel& resolved);

}  // namespace railopt::runner
