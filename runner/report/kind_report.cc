#include "runner/report/kind_report.h"

#include "runner/report/report.h"
#include "runner/report/selection.h"
#include "runner/report/study_folder.h"

namespace railopt::runner::report {

void KindReport::DefineGoals(StudyFolder*) const {}

std::vector<std::string> KindReport::GoalMetrics(const StudyFolder& folder) const {
  std::vector<std::string> metrics;
  for (const auto& g : folder.goals) metrics.push_back(g.name);
  return metrics;
}

Selection KindReport::Select(const StudyFolder& folder, const ReportOptions& options) const {
  return {.front = {}, .chosen = ChooseResultCases(folder, options.max_chosen)};
}

void KindReport::WriteSections(Page*, const StudyFolder&, const Selection&,
                               const ReportOptions&) const {}

void KindReport::NavLinks(std::ostream&) const {}

// Temporary: the study kinds' registry (runner/study_kind.h) replaces this
// function by a virtual of its StudyKind, so that a new kind brings its report
// without a change here.
std::unique_ptr<KindReport> KindReportFor(const std::string& kind) {
  if (kind == "pareto") return MakeParetoReport();
  if (kind == "optimize") return MakeOptimizeReport();
  if (kind == "sweep") return MakeSweepReport();
  if (kind == "reproduce") return MakeReproduceReport();
  return MakeEvaluateReport();  // evaluate, identify and any kind without a section
}

}  // namespace railopt::runner::report
