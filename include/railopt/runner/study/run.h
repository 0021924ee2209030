// Running a study file: the options every study kind takes, the result every
// kind returns, and the exit codes. The kinds themselves are registered types
// (include/railopt/runner/study/study_kind.h, runner/kinds/).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/runner/base/json_value.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

class StudyKind;
struct StudyResult;

struct RunOptions {
  std::vector<Assignment> overrides;  // --set, applied after the study's own values
  // --set on the study file's own tables (include/railopt/runner/study/study_overrides.h): moved
  // out of `overrides` when the study is parsed.
  std::vector<Assignment> study_overrides;
  bool record_tables = false;  // time traces / spectra (when writing --out)
  int threads = 0;             // 0: all cores
  // The study's output folder. Design studies (optimize, sweep, pareto) keep
  // their case database there (include/railopt/runner/record/recorder.h).
  std::string out_dir;
  bool overwrite = false;                   // replace a study already in out_dir
  bool resume = false;                      // continue the study recorded in out_dir
  std::vector<std::string> override_texts;  // the --set arguments as typed (recorded)
  double max_wall_time_s = 0.0;             // 0: no budget (else overrides the study's)
  bool show_progress = true;                // progress lines on stderr
};

struct CaseResult {
  std::string name;
  std::string model_name;
  std::vector<std::pair<std::string, ParameterValue>> inputs;
  Evaluation evaluation;
  double wall_time_s = 0.0;
};

// What a kind's result holds beyond what every study's has (a reproduce
// study's comparison rows, a design study's verified designs), written by the
// kind's own code: the JSON document's entries, the text, the files in --out.
class KindResult {
 public:
  virtual ~KindResult() = default;
  // Adds the kind's top-level entries to the --json document.
  virtual void AddJson(nlohmann::json& document) const = 0;
  // The kind's own text output in place of the generic one; empty: the generic
  // text (the summary, the kind's summary text, the first case).
  virtual std::string Text(const StudyResult& /*result*/) const { return {}; }
  // Lines after the summary in the generic text.
  virtual void WriteSummaryText(std::ostream& /*out*/) const {}
  // The kind's files in the output folder (`write` writes one atomically).
  virtual void WriteFiles(const StudyResult& /*result*/, const std::string& /*command*/,
                          const std::function<void(const std::string& file_name,
                                                   const std::string& content)>& /*write*/) const {}
  // False when the kind's own figures fail the study (a thesis row outside
  // its tolerance).
  virtual bool success() const { return true; }
};

struct StudyResult {
  std::string path;
  const StudyKind* kind = nullptr;
  std::string name;
  std::string title;
  std::vector<CaseResult> cases;
  double wall_time_s = 0.0;
  // Kind-specific entries of the JSON "summary" (optimize: evaluations,
  // termination, constraint violation, ...), as the kind's typed summary
  // serialized them (runner/kinds/).
  JsonValue summary;  // an object
  // Design studies with --out: the case database's statistics, and why the
  // recorder stopped if it did (a full disk, a folder removed under it).
  std::optional<CaseRecorder::Statistics> record;
  std::string recorder_error;
  // The kind's own part of the result (nullptr: none).
  std::shared_ptr<const KindResult> kind_result;
  // False when the study's own goal failed (optimize: no feasible point).
  bool goal_met = true;
  // All cases evaluated without failure and the kind's own figures met.
  bool success() const;
  // False when the case recorder stopped during the study: recorder_error says
  // why, and the database holds only the cases committed before it stopped.
  bool record_complete() const;
  std::string kind_name() const;
};

// Exit codes of `railopt` (docs/cli.md). A script that runs studies overnight
// tells the outcomes apart by these alone.
enum ExitCode : int {
  kExitSuccess = 0,
  kExitFailedCase = 1,        // a case failed, a thesis figure is off, no feasible point
  kExitBadInput = 2,          // file, key or line named on stderr
  kExitUnexpected = 3,        // a bug
  kExitRecordIncomplete = 4,  // the result is printed, but the case database is incomplete
  kExitInterrupted = 130,     // SIGINT/SIGTERM; `railopt resume DIR` continues
};

// The exit code for a study that ran to its end (or was interrupted). An
// interruption comes first, then an incomplete record (the one outcome a
// rerun cannot reconstruct from the database), then the study's own success.
ExitCode StudyExitCode(const StudyResult& result, bool interrupted);

// Evaluates one resolved model (the building block of every study kind).
CaseResult EvaluateCase(const std::string& name, const ResolvedModel& resolved,
                        const RunOptions& options);
// The same with the model and its parameters apart (`parameters` of `model`'s
// schema, validated by the caller).
CaseResult EvaluateCase(const std::string& name, const Model& model, const ParameterSet& parameters,
                        const RunOptions& options);

// Throws UserError for bad input (before any evaluation where it can be known).
StudyResult RunStudy(const std::string& path, const RunOptions& options);

}  // namespace railopt::runner
