// What a study run produces: the JSON document of `--json`, the human-readable
// text, the keys listing of `railopt keys`, and the files written into `--out`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

// {"cases": [{"name": ..., "inputs": {...}, "metrics": {...}, "status": ..., ...}], ...}
nlohmann::json ToJson(const StudyResult& result);

// The "recorder" entry of a design study's summary (JSON output and the
// summary stored in its case database).
nlohmann::json RecordJson(const CaseRecorder::Statistics& statistics);

// Metrics of each case and, for a reproduce study, the comparison table.
std::string HumanReport(const StudyResult& result);

// A progress message on stderr, each line prefixed "[railopt] " (docs/cli.md,
// "Output": stderr holds progress lines and errors only).
void PrintProgress(const std::string& text);

// Every settable key of a resolved model: key, value, unit, valid range, where
// the value came from, description.
std::string KeysListing(const ResolvedModel& resolved);

// `name` with every character but letters, digits, '-', '_' and '.' replaced
// by '_': the file name WriteOutputs gives a case's table, and the one the
// report looks for.
std::string SafeFileName(const std::string& name);

// Writes cases.json, metrics.csv, one CSV per recorded table and, for a
// reproduce study, its markdown report into `directory` (created if needed).
// Each file is written to a temporary name and renamed, so a reader never sees a
// half-written result. Throws UserError when the directory cannot be written.
void WriteOutputs(const StudyResult& result, const std::string& directory,
                  const std::string& command);

// WriteOutputs for a study that has run: a failure to write (a full disk, the
// folder removed or not writable) does not lose the result. It is recorded in
// result->recorder_error, so the summary says why and the exit code is 4 (the
// result printed, the record incomplete), and the caller still prints it.
void WriteStudyOutputs(StudyResult* result, const std::string& directory,
                       const std::string& command);

}  // namespace railopt::runner
