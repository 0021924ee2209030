#include <railopt/runner/study/output.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <railopt/core/format.h>
#include <railopt/runner/base/json_values.h>
#include <railopt/runner/base/version_info.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;

// Tables of more rows are named, not printed, in the human-readable text.
constexpr size_t kLongestPrintedTable = 60;

void WriteAtomically(const fs::path& path, const std::string& content) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file) throw UserError(SourceLocation{path.string(), 0}, "", "cannot write file");
    file << content;
    file.flush();
    if (!file) {
      // A full disk: the partial file goes, the previous complete one (if any) stays.
      file.close();
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw UserError(SourceLocation{path.string(), 0}, "", "write failed");
    }
  }
  fs::rename(temporary, path);
}

std::string TableCsv(const Table& table) {
  std::ostringstream out;
  out << std::setprecision(9);
  for (const std::string& comment : table.comments) out << "# " << comment << '\n';
  for (size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << table.columns[c];
  out << '\n';
  for (size_t r = 0; r < table.rows(); ++r) {
    for (size_t c = 0; c < table.data.size(); ++c) out << (c ? "," : "") << table.data[c][r];
    out << '\n';
  }
  return out.str();
}

}  // namespace

std::string SafeFileName(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    out += keep ? c : '_';
  }
  return out;
}

nlohmann::json RecordJson(const CaseRecorder::Statistics& statistics) {
  return {{"cases", statistics.cases},
          {"duplicates", statistics.duplicates},
          {"transactions", statistics.transactions},
          {"checkpoints", statistics.checkpoints},
          {"writer_cpu_s", statistics.writer_cpu_s},
          {"render_s", statistics.render_s}};
}

// The kind's summary with the recorder's outcome.
static nlohmann::json KindSummary(const StudyResult& result) {
  nlohmann::json summary = *result.summary;
  if (result.record) summary["recorder"] = RecordJson(*result.record);
  if (!result.recorder_error.empty()) summary["recorder_error"] = result.recorder_error;
  return summary;
}

nlohmann::json ToJson(const StudyResult& result) {
  nlohmann::json cases = nlohmann::json::array();
  for (const auto& c : result.cases) {
    nlohmann::json inputs = nlohmann::json::object();
    for (const auto& [key, value] : c.inputs) inputs[key] = ValueJson(value);
    const nlohmann::json metrics = MetricsJson(c.evaluation.metrics);
    nlohmann::json entry = {{"name", c.name},
                            {"model", c.model_name},
                            {"inputs", inputs},
                            {"metrics", metrics},
                            {"status", ToString(c.evaluation.status)},
                            {"wall_time_s", c.wall_time_s}};
    if (!c.evaluation.ok()) entry["reason"] = c.evaluation.reason;
    cases.push_back(std::move(entry));
  }
  nlohmann::json document = nlohmann::json::object();
  StampVersion(&document);
  document["cases"] = cases;
  nlohmann::json summary = {{"study", result.name},
                            {"kind", result.kind_name()},
                            {"cases", result.cases.size()},
                            {"wall_time_s", result.wall_time_s},
                            {"success", result.success()}};
  const nlohmann::json kind_summary = KindSummary(result);
  for (const auto& [key, value] : kind_summary.items()) summary[key] = value;
  document["summary"] = summary;
  if (result.kind_result) result.kind_result->AddJson(document);
  return document;
}

namespace {

// A summary entry as one line: a long object shows its scalar members and
// the size of its lists and tables; the whole entry is in --json.
std::string SummaryText(const nlohmann::json& value) {
  constexpr size_t kLongestSummaryLine = 200;
  const std::string dumped = value.dump();
  if (dumped.size() <= kLongestSummaryLine) return dumped;
  // A stream, not operator+ on temporaries: GCC 12 warns (-Wrestrict) on those.
  std::ostringstream out;
  auto entries = [&out](const nlohmann::json& v) { out << "(" << v.size() << " entries: --json)"; };
  if (!value.is_object()) {
    entries(value);
    return out.str();
  }
  out << "{";
  bool first = true;
  for (const auto& [key, member] : value.items()) {
    out << (first ? "" : ", ") << key << ": ";
    first = false;
    if (member.is_structured()) {
      entries(member);
    } else {
      out << member.dump();
    }
  }
  out << "}";
  return out.str();
}

}  // namespace

void PrintProgress(const std::string& text) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    std::fprintf(stderr, "[railopt] %s\n", line.c_str());
}

std::string HumanReport(const StudyResult& result) {
  std::ostringstream out;
  if (!result.title.empty()) out << result.title << "\n";
  if (result.kind_result) {
    const std::string text = result.kind_result->Text(result);
    if (!text.empty()) return out.str() + text;
  }
  const nlohmann::json kind_summary = KindSummary(result);
  for (const auto& [key, value] : kind_summary.items()) {
    out << key << ": " << SummaryText(value) << "\n";
  }
  if (result.kind_result) result.kind_result->WriteSummaryText(out);
  // A design study prints its first case (the best design of an optimization);
  // every case is in --json, --out and `railopt cases`.
  const size_t shown = result.kind->is_single_evaluation()
                           ? result.cases.size()
                           : std::min<size_t>(1, result.cases.size());
  if (shown < result.cases.size()) {
    out << result.cases.size() << " cases; the first is shown (all: --json, --out DIR, "
        << "railopt cases DIR)\n";
  }
  for (size_t index = 0; index < shown; ++index) {
    const auto& c = result.cases[index];
    out << "case " << c.name << " (model " << c.model_name
        << "): " << ToString(c.evaluation.status);
    if (!c.evaluation.ok()) out << ": " << c.evaluation.reason;
    out << "\n";
    size_t width = 0;
    for (const auto& [key, value] : c.evaluation.metrics.items())
      width = std::max(width, key.size());
    for (const auto& [key, value] : c.evaluation.metrics.items()) {
      out << "  " << std::left << std::setw(static_cast<int>(width)) << key << "  "
          << ReportNumber(value, 6) << "\n";
    }
    for (const auto& table : c.evaluation.tables) {
      if (table.name == "trace") continue;        // long; written to --out only
      if (table.rows() > kLongestPrintedTable) {  // a spectrum: its CSV is the place
        out << "\n  table " << table.name << ": " << table.rows()
            << " rows (--out DIR: " << SafeFileName(c.name + "-" + table.name + ".csv") << ")\n";
        continue;
      }
      out << "\n  table " << table.name << "\n  ";
      for (const auto& column : table.columns) out << std::setw(16) << column;
      out << "\n";
      for (size_t r = 0; r < table.rows(); ++r) {
        out << "  ";
        for (const auto& column : table.data) out << std::setw(16) << ReportNumber(column[r], 5);
        out << "\n";
      }
    }
  }
  return out.str();
}

std::string KeysListing(const ResolvedModel& resolved) {
  std::ostringstream out;
  out << "model " << resolved.model->name() << ": " << resolved.model->description() << "\n";
  size_t key_width = 4, value_width = 6, unit_width = 5, range_width = 6;
  for (const auto& spec : resolved.model->schema().specs()) {
    key_width = std::max(key_width, spec.key.size());
    value_width =
        std::max(value_width, railopt::ToString(resolved.parameters.Value(spec.key)).size());
    unit_width = std::max(unit_width, spec.unit.size());
    range_width = std::max(range_width, spec.RangeText().size());
  }
  auto cell = [&out](const std::string& text, size_t width) {
    out << std::left << std::setw(static_cast<int>(width + 2)) << text;
  };
  cell("key", key_width);
  cell("value", value_width);
  cell("unit", unit_width);
  cell("valid", range_width);
  out << "source; description\n";
  for (const auto& spec : resolved.model->schema().specs()) {
    const auto& where = resolved.parameters.Source(spec.key);
    cell(spec.key, key_width);
    cell(railopt::ToString(resolved.parameters.Value(spec.key)), value_width);
    cell(spec.unit.empty() ? "-" : spec.unit, unit_width);
    cell(spec.RangeText(), range_width);
    out << (where.file.empty() ? "default" : where.ToString()) << "; " << spec.description;
    if (!spec.symbol.empty()) out << " [" << spec.symbol << "]";
    out << "\n";
  }
  return out.str();
}

void WriteOutputs(const StudyResult& result, const std::string& directory,
                  const std::string& command) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error)
    throw UserError(SourceLocation{directory, 0}, "",
                    "cannot create output folder: " + error.message());
  const fs::path root(directory);
  WriteAtomically(root / (result.name + ".json"), ToJson(result).dump(2) + "\n");
  // metrics.csv: one row per case, the union of metric names as columns.
  std::vector<std::string> names;
  for (const auto& c : result.cases) {
    for (const auto& [key, value] : c.evaluation.metrics.items()) {
      if (std::find(names.begin(), names.end(), key) == names.end()) names.push_back(key);
    }
  }
  std::ostringstream csv;
  csv << std::setprecision(9) << "case,status";
  for (const auto& name : names) csv << "," << name;
  csv << "\n";
  for (const auto& c : result.cases) {
    csv << '"' << c.name << "\"," << ToString(c.evaluation.status);
    for (const auto& name : names) {
      const double* value = c.evaluation.metrics.Find(name);
      csv << ",";
      if (value && !Metrics::IsAbsent(*value)) csv << *value;  // absent: an empty cell
    }
    csv << "\n";
  }
  WriteAtomically(root / (result.name + "-metrics.csv"), csv.str());
  for (const auto& c : result.cases) {
    for (const auto& table : c.evaluation.tables) {
      WriteAtomically(root / SafeFileName(c.name + "-" + table.name + ".csv"), TableCsv(table));
    }
  }
  if (result.kind_result) {
    result.kind_result->WriteFiles(
        result, command, [&root](const std::string& file_name, const std::string& content) {
          WriteAtomically(root / file_name, content);
        });
  }
}

void WriteStudyOutputs(StudyResult* result, const std::string& directory,
                       const std::string& command) {
  try {
    WriteOutputs(*result, directory, command);
  } catch (const std::exception& e) {
    const std::string why = "writing the results to " + directory + " failed: " + e.what();
    result->recorder_error =
        result->recorder_error.empty() ? why : result->recorder_error + "; " + why;
  }
}

}  // namespace railopt::runner
