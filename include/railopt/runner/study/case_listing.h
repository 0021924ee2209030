// What `railopt cases` prints: the recorded cases of a study folder as an
// aligned text table, as CSV (every input and metric a column) or as the
// JSON document of listings.h, written case by case from a source that is
// read again for each pass (the columns, the widths, the rows), so that a
// listing of any number of cases holds one case at a time.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>

namespace railopt::runner {

// Calls its argument once per case, in id order, every time it is called.
using CaseVisitor = std::function<void(const RecordedCase&)>;
using CaseSource = std::function<void(const CaseVisitor&)>;

CaseSource CasesOf(const std::vector<RecordedCase>& cases);
// The cases `where` matches (CaseReader::Cases), read from the database on
// every pass; `reader` must outlive the source.
CaseSource CasesOf(const CaseReader& reader, const std::string& where);

// The text table (8 significant digits, one line per case, a count at the
// end) or CSV (numbers in their shortest exact form).
void WriteCasesTable(const CaseSource& cases, bool csv, std::ostream& out);
std::string CasesTable(const std::vector<RecordedCase>& cases, bool csv);
// CasesJson(cases).dump(2) and a newline, byte for byte, one case at a time.
void WriteCasesJson(const CaseSource& cases, std::ostream& out);

}  // namespace railopt::runner
