// The cases of an evaluate or reproduce study and their metrics
// (evaluate_section.cc).
#pragma once

#include <railopt/runner/report/page.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {

// Every case's metrics (all of them for a single case, with units), the
// metrics a reproduce study compares with the thesis first.
void CasesSection(Page* page, const StudyFolder& f);

// The link to it in the page's navigation.
void CasesNavLink(std::ostream& html);

}  // namespace railopt::runner::report
