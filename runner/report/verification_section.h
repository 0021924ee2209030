// The report's section on a [verify] study: each verified design's variables
// with the search model's and the verify model's metrics side by side, their
// relative difference, and the verify model's failure reason where it failed.
#pragma once

#include <railopt/runner/report/page.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {

// Writes nothing for a study without a verification.
void VerificationSection(Page* page, const StudyFolder& f);
// The section's link in the page's navigation (nothing without one).
void VerificationNavLink(std::ostream& html, const StudyFolder& f);

}  // namespace railopt::runner::report
