// The chosen designs' section, the same for every kind: their table (design
// studies), then their spectra (vehicle models: acceleration PSDs, 1/3-octave
// spectra against ISO 2631, stroke and actuator force PSDs) or time traces
// (pneumatic models).
#pragma once

#include <vector>

#include <railopt/runner/report/page.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {

void ChosenSection(Page* page, const StudyFolder& f, const std::vector<Chosen>& chosen);

}  // namespace railopt::runner::report
