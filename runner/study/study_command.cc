#include <railopt/runner/study/study_command.h>

#include <railopt/runner/record/recorder.h>
#include <railopt/runner/record/recording_problem.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/study_file.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

std::vector<Assignment> Overrides(const std::vector<std::string>& sets) {
  std::vector<Assignment> overrides;
  for (const auto& text : sets) overrides.push_back(ParseOverride(text));
  return overrides;
}

// The --set arguments recorded one per line.
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '\n') {
      if (!line.empty()) lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

StudyOutcome Finish(StudyResult result, const std::string& out_dir, std::string command) {
  if (!out_dir.empty()) WriteStudyOutputs(&result, out_dir, command);
  StudyOutcome outcome{std::move(result), kExitSuccess, std::move(command)};
  outcome.exit_code = StudyExitCode(outcome.result, StopRequested());
  return outcome;
}

}  // namespace

StudyOutcome RunStudyCommand(const RunRequest& request) {
  RunOptions options;
  options.show_progress = !request.quiet;
  options.overrides = Overrides(request.sets);
  options.override_texts = request.sets;
  // A single evaluation's traces are its result; a design study's are asked for.
  options.record_tables =
      !request.out_dir.empty() &&
      (request.traces || StudyKindOf(request.study_path).is_single_evaluation());
  options.threads = request.threads;
  options.out_dir = request.out_dir;
  options.overwrite = request.overwrite;
  options.max_wall_time_s = request.max_time_s;
  StudyResult result = RunStudy(request.study_path, options);
  return Finish(std::move(result), request.out_dir,
                "railopt run " + request.study_path +
                    (request.out_dir.empty() ? "" : " --out " + request.out_dir));
}

StudyOutcome ResumeStudyCommand(const std::string& directory, int threads, bool quiet) {
  RunOptions options;
  options.show_progress = !quiet;
  const auto metadata = CaseReader::Open(directory)->metadata();
  options.override_texts = Lines(metadata.overrides);
  options.overrides = Overrides(options.override_texts);
  options.threads = threads > 0 ? threads : metadata.threads;
  options.out_dir = directory;
  options.resume = true;
  StudyResult result = RunStudy(metadata.study_path, options);
  return Finish(std::move(result), directory, "railopt resume " + directory);
}

}  // namespace railopt::runner
