#include <railopt/runner/report/reevaluation.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <railopt/core/error.h>
#include <railopt/optim/scenarios.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner::report {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::optional<ModelStudy> LoadBaseModel(StudyFolder* f) {
  if (f->model_path.empty()) return std::nullopt;
  try {
    return LoadModelStudy(f->model_path);
  } catch (const UserError& error) {
    f->warnings.push_back(std::string("the chosen designs cannot be re-evaluated: ") +
                          error.what());
    return std::nullopt;
  }
}

void FillUnits(StudyFolder* f, const std::optional<ModelStudy>& model) {
  if (!model) return;
  try {
    const ResolvedModel resolved = Resolve(*model, f->base_assignments);
    for (auto& v : f->variables) {
      if (const ParameterSpec* spec = resolved.model->schema().Find(v.key)) v.unit = spec->unit;
    }
  } catch (const UserError& error) {
    f->warnings.push_back(std::string("the model study does not resolve: ") + error.what());
  }
}

void Reevaluate(StudyFolder* f, const ModelStudy& model, Chosen* chosen) {
  std::vector<Assignment> assignments = f->base_assignments;
  for (const auto& [key, value] : chosen->design.inputs) {
    assignments.push_back(
        {key, ParameterValue(value), SourceLocation{"design " + chosen->design.name, 0}});
  }
  try {
    const ResolvedModel resolved = Resolve(model, assignments);
    RunOptions run;
    run.record_tables = true;
    const CaseResult result = EvaluateCase(chosen->role, resolved, run);
    chosen->evaluation = result.evaluation;
    chosen->has_tables = !result.evaluation.tables.empty();
    // The plotted spectra must belong to the tabulated design: the recorded
    // metrics and the re-evaluated ones agree unless the model or its data files
    // changed since the run.
    double worst = 0.0;
    std::string worst_name;
    for (const auto& [name, value] : chosen->design.metrics.items()) {
      const double* now = result.evaluation.metrics.Find(name);
      if (const auto in = optim::ParseScenarioMetric(name);
          now == nullptr && in && in->scenario == f->spectra_scenario) {
        now = result.evaluation.metrics.Find(in->metric);  // NAME@first scenario
      }
      // Absent now (an old database recorded 0 for a metric not computed): no
      // change of the model.
      if (now == nullptr || !std::isfinite(value) || Metrics::IsAbsent(*now)) continue;
      const double diff = std::fabs(*now - value) / std::max(std::fabs(value), 1e-12);
      if (diff > worst) worst = diff, worst_name = name;
    }
    if (worst > 1e-6) {
      f->warnings.push_back(
          "re-evaluating design " + chosen->design.name + " (" + chosen->role + ") gives " +
          worst_name + " " + Fmt(100.0 * worst, 3) +
          " % away from the recorded value: the model study or its data "
          "files changed since the run, so its plotted spectra are of today's model");
    }
  } catch (const UserError& error) {
    f->warnings.push_back("design " + chosen->design.name +
                          " cannot be re-evaluated: " + error.what());
  }
}

std::optional<Table> ReadTableCsv(const fs::path& path, const std::string& name) {
  std::ifstream file(path);
  if (!file) return std::nullopt;
  Table table;
  table.name = name;
  std::string line;
  do {  // "# ..." comment lines (Table::comments) precede the header
    if (!std::getline(file, line)) return std::nullopt;
  } while (line.starts_with('#'));
  std::stringstream header(line);
  std::string cell;
  while (std::getline(header, cell, ',')) table.columns.push_back(cell);
  table.data.assign(table.columns.size(), {});
  while (std::getline(file, line)) {
    std::stringstream row(line);
    for (size_t c = 0; c < table.columns.size(); ++c) {
      if (!std::getline(row, cell, ',')) cell.clear();
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      table.data[c].push_back(end != cell.c_str() ? v : kNaN);
    }
  }
  return table;
}

void TablesFromFiles(const StudyFolder& f, Chosen* chosen) {
  for (const char* name : {"psd", "third_octave", "trace"}) {
    const fs::path path =
        fs::path(f.directory) / SafeFileName(chosen->design.name + "-" + name + ".csv");
    if (auto table = ReadTableCsv(path, name))
      chosen->evaluation.tables.push_back(std::move(*table));
  }
  chosen->has_tables = !chosen->evaluation.tables.empty();
}

const Table* FindTable(const Evaluation& e, const std::string& name) {
  for (const auto& t : e.tables) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const std::vector<double>* Column(const Table& t, const std::string& name) {
  for (size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i] == name && i < t.data.size()) return &t.data[i];
  }
  return nullptr;
}

}  // namespace railopt::runner::report
