#include <railopt/runner/report/study_folder.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "evaluation_stream.h"
#include <railopt/core/error.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner::report {
namespace {

namespace fs = std::filesystem;

Design FromJsonCase(const nlohmann::json& c) {
  Design d;
  d.name = c.value("name", std::string("case"));
  d.status = c.value("status", std::string("ok"));
  d.ok = d.status == "ok";
  d.feasible = d.ok;
  d.reason = c.value("reason", std::string());
  d.wall_time_s = c.value("wall_time_s", 0.0);
  if (c.contains("inputs") && c["inputs"].is_object()) {
    for (const auto& [key, value] : c["inputs"].items()) {
      if (value.is_number()) {
        d.inputs.emplace_back(key, value.get<double>());
      } else if (value.is_string()) {
        d.others.emplace_back(key, value.get<std::string>());
      } else {
        d.others.emplace_back(key, value.dump());
      }
    }
  }
  if (c.contains("metrics") && c["metrics"].is_object()) {
    for (const auto& [key, value] : c["metrics"].items()) {
      d.metrics.AddRecorded(key, value.is_number() ? value.get<double>() : kNaN);  // null: absent
    }
  }
  return d;
}

// The result document: a JSON object with "cases" and "summary" (--out writes
// DIR/<study name>.json).
void FindResultDocument(StudyFolder* folder) {
  std::vector<fs::path> candidates;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder->directory, error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") {
      candidates.push_back(entry.path());
    }
  }
  std::sort(candidates.begin(), candidates.end());
  for (const auto& path : candidates) {
    nlohmann::json doc = nlohmann::json::parse(ReadText(path), nullptr, false);
    if (doc.is_discarded() || !doc.is_object() || !doc.contains("cases") ||
        !doc["cases"].is_array() || !doc.contains("summary") || !doc["summary"].is_object()) {
      continue;
    }
    const std::string kind = doc["summary"].value("kind", std::string());
    if (folder->doc.is_null() || (!folder->meta.kind.empty() && kind == folder->meta.kind)) {
      folder->doc = std::move(doc);
      folder->doc_file = path.filename().string();
    }
  }
}

// The recorded --set arguments, applied after the study's own `set`.
std::vector<Assignment> RecordedOverrides(StudyFolder* f) {
  std::vector<Assignment> overrides;
  std::istringstream lines(f->meta.overrides);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    try {
      overrides.push_back(ParseOverride(line));
    } catch (const UserError& error) {
      f->warnings.push_back("recorded override '" + line + "': " + error.what());
    }
  }
  return overrides;
}

// Key metrics: the goals' and constraints' metrics, then the headline metrics
// the model reports.
void DefineKeyMetrics(StudyFolder* f) {
  std::vector<std::string> keys;
  auto add = [&keys](const std::string& m) {
    if (!m.empty() && m != "objective" && std::find(keys.begin(), keys.end(), m) == keys.end()) {
      keys.push_back(m);
    }
  };
  for (const auto& m : f->kind_report->GoalMetrics(*f)) add(m);
  for (const auto& c : f->constraints) add(c.metric);
  const EvaluationTally& tally = f->tally;  // a headline metric no design computes is left out
  for (const auto& m : HeadlineMetrics()) {
    if (tally.present_metrics.count(m) && keys.size() < 6) add(m);
  }
  if (keys.empty()) {
    for (const auto& m : tally.first_metrics) add(m);
  }
  f->key_metrics = keys;
}

// The database's metadata, status and summary, then the result document.
void OpenSources(StudyFolder* f) {
  std::error_code error;
  if (!fs::is_directory(f->directory, error)) {
    throw UserError(SourceLocation{f->directory, 0}, "", "no such study folder");
  }
  f->has_db = fs::exists(DatabasePath(f->directory), error);
  if (f->has_db) {
    // UserError for a corrupt or foreign file. Read without writing into the
    // folder: the dashboard reads the outline of studies no one writes.
    const auto reader = CaseReader::OpenToRead(f->directory);
    f->meta = reader->metadata();
    f->status = reader->State("status").value_or("unknown");
    if (const auto summary = reader->State("summary")) {
      nlohmann::json s = nlohmann::json::parse(*summary, nullptr, false);
      if (s.is_object()) f->summary = s;
    }
    if (const auto verification = reader->State("verification")) {
      f->verification = VerificationFromJson(nlohmann::json::parse(*verification, nullptr, false));
    }
  }
  FindResultDocument(f);
  if (!f->verification && f->doc.is_object() && f->doc.contains("verification")) {
    f->verification = VerificationFromJson(f->doc["verification"]);
  }
  if (!f->has_db && f->doc.is_null()) {
    throw UserError(SourceLocation{f->directory, 0}, "",
                    "no study in this folder: neither cases.sqlite nor a result document "
                    "(run `railopt run STUDY.toml --out DIR` first)");
  }
  if (!f->doc.is_null()) {
    for (const auto& [key, value] : f->doc["summary"].items()) {
      if (!f->summary.contains(key)) f->summary[key] = value;
    }
    for (const auto& c : f->doc["cases"]) f->result_cases.push_back(FromJsonCase(c));
  }
}

// The study text as recorded, else the file the options or the summary name.
void FindStudyText(StudyFolder* f, const ReportOptions& options) {
  f->name = f->summary.value("study", std::string());
  f->study_path = f->meta.study_path;
  f->study_text = f->meta.study_text;
  if (f->study_text.empty()) {
    std::string path = options.study_path;
    if (path.empty()) path = f->summary.value("path", std::string());
    std::error_code error;
    if (!path.empty() && fs::is_regular_file(path, error)) {
      f->study_path = path;
      f->study_text = ReadText(path);
    }
  }
  if (f->name.empty()) {
    f->name = f->study_path.empty() ? fs::path(f->directory).filename().string()
                                    : fs::path(f->study_path).stem().string();
  }
}

// Every evaluation; the result cases take their feasibility (which the result
// document does not carry) from their recorded twin.
void ReadEvaluations(StudyFolder* f, const std::vector<RecordedCase>* cases) {
  f->all.clear();
  if (cases) {
    for (RecordedCase c : *cases)
      f->all.push_back(FromRecord(std::move(c), f->constraint_tolerance));
  } else {
    f->all = f->result_cases;
  }
  f->tally = EvaluationTally{};
  f->cloud = CloudSample{};
  TwinMatcher twins(&f->result_cases);
  for (const auto& d : f->all) {
    f->tally.Add(d);
    twins.Match(d);
  }
}

// The variables of a study file that names none: the first design's inputs.
void VariablesFromInputs(StudyFolder* f) {
  if (f->variables.empty() && !f->all.empty() && f->has_db) {
    for (const auto& [key, value] : f->all.front().inputs) f->variables.push_back({key, "", false});
  }
}

void KeyMetrics(StudyFolder* f, const ReportOptions& options) {
  DefineKeyMetrics(f);
  if (!options.metrics.empty()) f->key_metrics = options.metrics;
}

void StatusWarnings(StudyFolder* f) {
  const std::optional<StudyStatus> status = ParseStudyStatus(f->status);
  if (status == StudyStatus::kRunning) {
    f->warnings.push_back("the study is still running (or was killed): this report shows the " +
                          std::to_string(f->tally.evaluations) + " evaluations recorded so far");
  } else if (status == StudyStatus::kInterrupted || status == StudyStatus::kBudgetSpent) {
    f->warnings.push_back("the study stopped early (" + f->status + "); `railopt resume " +
                          f->directory + "` continues it");
  }
}

}  // namespace

bool SameInputs(const Design& a, const Design& b) {
  if (a.inputs.empty() || a.inputs.size() != b.inputs.size()) return false;
  for (const auto& [key, value] : a.inputs) {
    const double other = b.Input(key);
    if (!(std::fabs(other - value) <= 1e-12 * std::max(1.0, std::fabs(value)))) return false;
  }
  return true;
}

StudyFolder LoadFolderOutline(const std::string& directory, const ReportOptions& options) {
  StudyFolder f;
  f.directory = directory;
  OpenSources(&f);
  f.kind = !f.meta.kind.empty() ? f.meta.kind : f.summary.value("kind", std::string());
  // A folder without a kind holds a single evaluation; a kind this build does
  // not have gets the single evaluation's page.
  f.study_kind = f.kind.empty() ? &DefaultStudyKind() : FindStudyKind(f.kind);
  f.kind_report = f.study_kind != nullptr ? f.study_kind->MakeReport() : MakeEvaluateReport();
  FindStudyText(&f, options);
  ReadStudyFile(&f, RecordedOverrides(&f));
  return f;
}

void SetEvaluations(StudyFolder* f, const std::vector<RecordedCase>* cases,
                    const ReportOptions& options) {
  ReadEvaluations(f, cases);
  VariablesFromInputs(f);
  f->goals.clear();
  f->kind_report->DefineGoals(f);
  KeyMetrics(f, options);
}

StudyFolder LoadFolder(const std::string& directory, const ReportOptions& options) {
  StudyFolder f = LoadFolderOutline(directory, options);
  if (f.has_db) {
    // The goals first: the pass over the cases keeps the designs they need.
    f.goals.clear();
    f.kind_report->DefineGoals(&f);
    StreamEvaluations(&f, *CaseReader::Open(directory), options);
    VariablesFromInputs(&f);
    KeyMetrics(&f, options);
  } else {
    SetEvaluations(&f, nullptr, options);
  }
  StatusWarnings(&f);
  return f;
}

}  // namespace railopt::runner::report
