#include <railopt/runner/study/case_listing.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

#include <railopt/core/error.h>
#include <railopt/core/format.h>
#include <railopt/runner/study/listings.h>

namespace railopt::runner {
namespace {

// Column names: the inputs then the metrics, in order of first appearance.
struct CaseColumns {
  std::vector<std::string> inputs, metrics;
  void Add(const RecordedCase& c) {
    for (const auto& [key, value] : c.inputs)
      if (std::find(inputs.begin(), inputs.end(), key) == inputs.end()) inputs.push_back(key);
    for (const auto& [key, value] : c.metrics.items())
      if (std::find(metrics.begin(), metrics.end(), key) == metrics.end()) metrics.push_back(key);
  }
  std::vector<std::string> Header() const {
    std::vector<std::string> header = {"id", "status"};
    header.insert(header.end(), inputs.begin(), inputs.end());
    header.insert(header.end(), metrics.begin(), metrics.end());
    header.push_back("reason");
    return header;
  }
};

// One case's cells. CSV (machine-read): every number in its shortest exact
// form, so that it reads back bit for bit; text as it is (CsvField quotes it).
// The table (human-read): 8 significant digits.
std::vector<std::string> CaseCells(const RecordedCase& c, const CaseColumns& columns, bool csv) {
  auto number = [csv](double v) { return csv ? ExactNumber(v) : ReportNumber(v, 8); };
  std::vector<std::string> row = {std::to_string(c.id), ToString(c.status)};
  for (const auto& key : columns.inputs) {
    std::string cell;
    for (const auto& [k, v] : c.inputs) {
      if (k == key) cell = number(v);
    }
    row.push_back(cell);
  }
  for (const auto& key : columns.metrics) {
    const double* v = c.metrics.Find(key);
    // An absent metric: an empty CSV cell, "n/a" in the table.
    row.push_back(!v || (csv && Metrics::IsAbsent(*v)) ? "" : number(*v));
  }
  std::string reason = c.reason;
  if (!csv) std::replace(reason.begin(), reason.end(), '\n', ' ');  // one line per case
  row.push_back(reason);
  return row;
}

// Every line of `text` after a newline indented by `indent` spaces.
std::string Indented(const std::string& text, size_t indent) {
  std::string out(indent, ' ');
  for (char ch : text) {
    out += ch;
    if (ch == '\n') out.append(indent, ' ');
  }
  return out;
}

}  // namespace

CaseSource CasesOf(const std::vector<RecordedCase>& cases) {
  return [&cases](const CaseVisitor& visit) {
    for (const RecordedCase& c : cases) visit(c);
  };
}

CaseSource CasesOf(const CaseReader& reader, const std::string& where) {
  return [&reader, where](const CaseVisitor& visit) {
    reader.ForEachCase(where, [&visit](RecordedCase&& c) { visit(c); });
  };
}

void WriteCasesTable(const CaseSource& cases, bool csv, std::ostream& out) {
  CaseColumns columns;
  cases([&columns](const RecordedCase& c) { columns.Add(c); });
  const std::vector<std::string> header = columns.Header();
  if (csv) {
    // RFC 4180: comma-separated, CRLF-free text quoted when it must be.
    auto line = [&](const std::vector<std::string>& cells) {
      for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << CsvField(cells[i]);
      out << "\n";
    };
    line(header);
    cases([&](const RecordedCase& c) { line(CaseCells(c, columns, csv)); });
    return;
  }
  std::vector<size_t> width(header.size());
  for (size_t i = 0; i < header.size(); ++i) width[i] = header[i].size();
  long count = 0;
  cases([&](const RecordedCase& c) {
    const std::vector<std::string> row = CaseCells(c, columns, csv);
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
    ++count;
  });
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i)
      out << std::left << std::setw(static_cast<int>(width[i]) + 2) << cells[i];
    out << "\n";
  };
  line(header);
  cases([&](const RecordedCase& c) { line(CaseCells(c, columns, csv)); });
  out << count << " cases\n";
}

std::string CasesTable(const std::vector<RecordedCase>& cases, bool csv) {
  std::ostringstream out;
  WriteCasesTable(CasesOf(cases), csv, out);
  return out.str();
}

void WriteCasesJson(const CaseSource& cases, std::ostream& out) {
  // A first pass finds whether there is any case, and meets a bad condition
  // before anything is written.
  long count = 0;
  cases([&count](const RecordedCase&) { ++count; });
  const std::string empty = CasesJson({}).dump(2);
  if (count == 0) {
    out << empty << "\n";
    return;
  }
  // The empty document's "[]" opens onto the cases, each dumped at the depth
  // of an array element of the document (two levels: four spaces).
  const size_t at = empty.find("\"cases\": []");
  RAILOPT_CHECK(at != std::string::npos, "the cases document holds a \"cases\" array");
  const size_t open = at + std::string("\"cases\": [").size();
  out << empty.substr(0, open);
  bool first = true;
  cases([&](const RecordedCase& c) {
    out << (first ? "\n" : ",\n") << Indented(RecordedCaseJson(c).dump(2), 4);
    first = false;
  });
  out << "\n  " << empty.substr(open) << "\n";
}

}  // namespace railopt::runner
