// `railopt run` and `railopt resume` as functions: the options the command
// line takes, the study run, its outputs written into --out and the exit code.
// The CLI (apps/railopt) and the Python package (python/) both call these, so
// a study run from Python is recorded exactly as the CLI records it.
#pragma once

#include <string>
#include <vector>

#include <railopt/runner/study/run.h>

namespace railopt::runner {

struct RunRequest {
  std::string study_path;
  std::vector<std::string> sets;  // KEY=VALUE, as --set
  std::string out_dir;            // "" : nothing written
  int threads = 0;                // 0: all cores
  bool overwrite = false;
  double max_time_s = 0.0;  // 0: the study's own budget
  bool quiet = false;       // no progress lines on stderr
  bool traces = false;      // time traces and spectra for every case
};

struct StudyOutcome {
  StudyResult result;
  ExitCode exit_code = kExitSuccess;
  std::string command;  // as recorded in the outputs: "railopt run STUDY --out DIR"
};

// Runs the study and, with an out_dir, writes its outputs (a failed write is
// exit 4 with the result kept, include/railopt/runner/study/output.h). Throws UserError for bad
// input, before anything is evaluated where it can be known.
StudyOutcome RunStudyCommand(const RunRequest& request);

// Continues the study recorded in `directory` with its recorded options;
// threads <= 0: as recorded.
StudyOutcome ResumeStudyCommand(const std::string& directory, int threads, bool quiet);

}  // namespace railopt::runner
