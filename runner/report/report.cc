#include <railopt/runner/report/report.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "chosen_section.h"
#include "verification_section.h"
#include <railopt/core/error.h>
#include <railopt/runner/report/figures.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/page.h>
#include <railopt/runner/report/reevaluation.h>
#include <railopt/runner/report/selection.h>
#include <railopt/runner/report/study_folder.h>

namespace railopt::runner {

bool ReportOptions::IsValid(std::string* error) const {
  if (table_rows < 1) {
    if (error) *error = "table_rows must be >= 1";
    return false;
  }
  if (max_chosen < 1) {
    if (error) *error = "max_chosen must be >= 1";
    return false;
  }
  if (cloud_cases < 1) {
    if (error) *error = "cloud_cases must be >= 1";
    return false;
  }
  return true;
}

std::string ReportHtml(const std::string& directory, const ReportOptions& options) {
  using namespace report;
  std::string error;
  if (!options.IsValid(&error)) throw UserError(SourceLocation{directory, 0}, "", error);
  StudyFolder f = LoadFolder(directory, options);
  const KindReport& kind = *f.kind_report;
  Selection selection = kind.Select(f, options);
  const auto model = options.evaluate_designs ? LoadBaseModel(&f) : std::nullopt;
  FillUnits(&f, model);
  for (auto& c : selection.chosen) {
    if (model && !c.design.inputs.empty() && kind.design_study()) Reevaluate(&f, *model, &c);
    if (!c.has_tables) TablesFromFiles(f, &c);
  }
  Page page;
  CloudStatement(&page, f, selection);
  kind.WriteSections(&page, f, selection, options);
  VerificationSection(&page, f);
  ChosenSection(&page, f, selection.chosen);
  return PageHtml(f, page);
}

void WriteReport(const std::string& directory, const ReportOptions& options) {
  namespace fs = std::filesystem;
  const std::string html = ReportHtml(directory, options);
  const fs::path path = fs::path(directory) / "report.html";
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    if (!file) throw UserError(SourceLocation{path.string(), 0}, "", "cannot write the report");
    file << html;
    file.flush();
    if (!file) throw UserError(SourceLocation{path.string(), 0}, "", "writing the report failed");
  }
  fs::rename(temporary, path);
}

}  // namespace railopt::runner
