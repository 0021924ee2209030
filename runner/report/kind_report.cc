#include <railopt/runner/report/kind_report.h>

#include <railopt/runner/report/report.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>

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

}  // namespace railopt::runner::report
