// A study folder as the report reads it: the case database (every
// evaluation, the study file and its metadata; include/railopt/runner/record/recorder.h), the
// result document DIR/<name>.json (the chosen cases and the summary) and what the recorded study
// file says about variables, goals and constraints.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <railopt/runner/design/verification.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/report/text.h>
#include <railopt/runner/study/study_file.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
struct ReportOptions;
}

namespace railopt::runner::report {

// One evaluated design: a recorded case, or a case of the result document.
struct Design {
  std::string name;                                    // "best", "front-003", "#123"
  std::int64_t id = 0;                                 // case database id; 0: not from the database
  std::vector<std::pair<std::string, double>> inputs;  // numeric inputs
  std::vector<std::pair<std::string, std::string>> others;  // choice/flag/path inputs
  bool ok = true;
  std::string status = "ok";
  std::string reason;
  bool feasible = true;
  Metrics metrics;
  double objective = kNaN;
  std::vector<double> objectives;
  double wall_time_s = 0.0;

  double Input(const std::string& key) const {
    for (const auto& [k, v] : inputs) {
      if (k == key) return v;
    }
    return kNaN;
  }
  double Metric(const std::string& metric) const {
    const double* v = metrics.Find(metric);
    return v ? *v : kNaN;
  }
};

// Whether two designs have the same numeric inputs (false without inputs).
bool SameInputs(const Design& a, const Design& b);

struct VariableInfo {
  std::string key;
  std::string unit;
  bool log = false;
  std::string Label() const { return unit.empty() ? key : key + " (" + unit + ")"; }
};

struct ConstraintInfo {
  std::string metric;
  bool is_max = true;
  double bound = 0.0;
};

// One axis of the study's goal: a metric (pareto, optimize terms) or the
// weighted objective of an optimize study.
struct Goal {
  std::string name;   // metric name, or "objective"
  std::string label;  // axis label with unit
  int index = -1;     // pareto: position in RecordedCase::objectives
  double Of(const Design& d) const {
    if (name == "objective") return d.objective;
    if (index >= 0 && static_cast<size_t>(index) < d.objectives.size()) {
      return d.objectives[static_cast<size_t>(index)];
    }
    return d.Metric(name);
  }
};

// What every evaluation of the folder adds to the page, whether or not the
// page keeps the design itself (runner/report/evaluation_stream.cc).
struct EvaluationTally {
  size_t evaluations = 0, failed = 0, infeasible = 0;
  double evaluation_time_s = 0.0;          // summed over threads
  std::set<std::string> present_metrics;   // computed (not absent) by some design
  std::vector<std::string> first_metrics;  // the first design with any: its first 4
  void Add(const Design& d);

 private:
  std::vector<std::string> names_;  // the last design's metric names
  std::vector<bool> seen_;          // whether each is in present_metrics
};

// What the clouds of evaluations draw: every evaluation, or (sampled) a
// fixed-size deterministic sample and the designs kept beside it.
struct CloudSample {
  bool sampled = false;
  size_t sample = 0;            // cases of the hash sample
  size_t improvements = 0;      // evaluations that lowered the best feasible objective
  bool front_searched = false;  // the recorded front kept (no front in the result document)
};

struct StudyFolder {
  std::string directory;
  bool has_db = false;
  RecorderMetadata meta;
  std::string status;
  nlohmann::json summary = nlohmann::json::object();
  nlohmann::json doc;  // the result document (null when absent)
  std::string doc_file;
  std::string kind;
  // The registered kind of that name (nullptr: a kind this build does not
  // have), and what it contributes to the page.
  const StudyKind* study_kind = nullptr;
  std::unique_ptr<KindReport> kind_report;
  std::string name;
  std::string study_text;
  std::string study_path;
  // Every evaluation (database), else the JSON cases; above
  // ReportOptions::cloud_cases, the sample and the kept designs (`cloud`).
  std::vector<Design> all;
  EvaluationTally tally;  // over every evaluation
  CloudSample cloud;
  std::vector<Design> result_cases;  // the JSON document's cases
  // [verify]: the database's state "verification", else the result document's.
  std::optional<Verification> verification;
  std::vector<Goal> goals;
  std::vector<std::string> key_metrics;
  std::vector<std::string> warnings;

  // What the recorded study file says (ReadStudyFile, study_outline.cc).
  std::string title;
  std::vector<VariableInfo> variables;
  std::vector<ConstraintInfo> constraints;
  double constraint_tolerance = 1.0e-6;
  std::vector<std::string> objective_metrics;  // [objectives] metrics (pareto)
  std::vector<std::string> objective_terms;    // the metrics of [objective] terms (optimize)
  std::string model_path;                      // the model study a design study varies
  std::vector<Assignment> base_assignments;    // its [study] set, then the recorded --set
  // A study over [[scenarios]]: the first scenario, whose set ends
  // base_assignments: the chosen designs' spectra are of that scenario.
  std::string spectra_scenario;
};

// Reads the folder: the database, the result document, the study file, the
// kind's goals and the key metrics. Throws UserError for a folder without a
// study or with a corrupt database.
StudyFolder LoadFolder(const std::string& directory, const ReportOptions& options);

// LoadFolder in two steps, for a reader that chooses the evaluations itself
// (the dashboard, runner/serve: a sample of a large study). The folder without
// its evaluations, its database read without writing into the folder
// (CaseReader::OpenToRead).
StudyFolder LoadFolderOutline(const std::string& directory, const ReportOptions& options);
// Sets f->all and f->tally from `cases` (nullptr: the result document's
// cases), then the goals and key metrics; may be called again with other cases.
void SetEvaluations(StudyFolder* f, const std::vector<RecordedCase>* cases,
                    const ReportOptions& options);

// What the recorded study text says about variables, goals, constraints, the
// title and the model study it varies, read by the study kind's own parser with
// the recorded overrides; a study text that no longer parses (a model study
// moved or changed since the run) is a warning. Reads f->study_text,
// study_path, study_kind; fills title, variables, constraints,
// constraint_tolerance, objective_metrics, objective_terms, model_path,
// base_assignments and spectra_scenario.
void ReadStudyFile(StudyFolder* f, const std::vector<Assignment>& overrides);

}  // namespace railopt::runner::report
