// Tables of designs: the design variables with units, the objective where the
// kind has one, the key metrics with units.
#pragma once

#include <string>
#include <vector>

#include <railopt/runner/report/page.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner::report {

// A number cell.
std::string Cell(double v);
// A metric's cell: "n/a" for a metric the evaluation left absent (its
// configuration does not compute it), "–" for none (nullptr: no such metric).
std::string MetricCell(const double* value);
// The same for a design; a failed design has no metrics ("–").
std::string MetricCell(const Design& d, const std::string& metric);

// One row per design; `roles` (when not empty) in a column after the name.
void DesignTable(Page* page, const StudyFolder& f, const std::vector<Design>& rows,
                 const std::vector<std::string>& roles);

// The "best designs" section: heading, an optional note, the table.
void BestTable(Page* page, const StudyFolder& f, const std::string& heading,
               const std::string& note, const std::vector<Design>& rows);

}  // namespace railopt::runner::report
