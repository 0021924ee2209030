// railopt command line. Parses arguments and calls the study runner; holds no
// logic of its own. Exit codes: runner::ExitCode (runner/run.h, docs/cli.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "runner/model_registry.h"
#include "runner/output.h"
#include "runner/recorder.h"
#include "runner/recording_problem.h"
#include "runner/report/report.h"
#include "runner/run.h"
#include "runner/study_file.h"

namespace {

std::vector<railopt::runner::Assignment> Overrides(const std::vector<std::string>& sets) {
  std::vector<railopt::runner::Assignment> overrides;
  for (const auto& text : sets) overrides.push_back(railopt::runner::ParseOverride(text));
  return overrides;
}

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

int Report(const railopt::runner::StudyResult& result, const std::string& out_dir,
           const std::string& command, bool json) {
  if (!out_dir.empty()) railopt::runner::WriteOutputs(result, out_dir, command);
  if (json) {
    std::cout << railopt::runner::ToJson(result).dump(2) << "\n";
    std::cerr << railopt::runner::HumanReport(result);
  } else {
    std::cout << railopt::runner::HumanReport(result);
  }
  return railopt::runner::StudyExitCode(result, railopt::runner::StopRequested());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"railopt: design engine for active lateral suspensions of rail vehicles"};
  app.require_subcommand(1);

  std::string study_path;
  std::string directory;
  std::vector<std::string> sets;
  std::string out_dir;
  std::string where;
  bool json = false;
  bool csv = false;
  bool overwrite = false;
  bool quiet = false;
  bool traces = false;
  int threads = 0;
  double max_time = 0.0;

  CLI::App* run = app.add_subcommand("run", "Run a study file");
  run->add_option("study", study_path, "Study file (TOML)")->required();
  run->add_option("--set", sets, "Override a parameter: KEY=VALUE (dotted TOML path)");
  run->add_option("--out", out_dir, "Output folder: results, reports and the case database");
  run->add_flag("--json", json, "Print one JSON document on stdout, logs on stderr");
  run->add_option("--threads", threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--overwrite", overwrite, "Replace a study already recorded in --out");
  run->add_option("--max-time", max_time, "Wall-time budget in seconds (design studies)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", quiet, "No progress lines on stderr");
  run->add_flag("--traces", traces,
                "Write time traces and spectra CSVs into --out for every case (default: only "
                "for a single-evaluation study)");

  CLI::App* resume = app.add_subcommand("resume", "Continue an interrupted study from its folder");
  resume->add_option("dir", directory, "The study's output folder")->required();
  resume->add_flag("--json", json, "Print one JSON document on stdout, logs on stderr");
  resume->add_option("--threads", threads, "Worker threads (default: as recorded)")
      ->check(CLI::NonNegativeNumber);
  resume->add_flag("--quiet", quiet, "No progress lines on stderr");

  CLI::App* cases = app.add_subcommand("cases", "Query the recorded cases of a study folder");
  cases->add_option("dir", directory, "The study's output folder")->required();
  cases->add_option("--where", where,
                    "SQL condition over id, status, reason and every input and metric by name");
  cases->add_flag("--csv", csv, "CSV on stdout");

  CLI::App* report = app.add_subcommand("report", "Write DIR/report.html for a study folder");
  report->add_option("dir", directory, "The study's output folder")->required();

  CLI::App* keys = app.add_subcommand("keys", "List every settable key of a model study");
  keys->add_option("study", study_path, "Model study file (TOML)")->required();
  keys->add_option("--set", sets, "Override a parameter: KEY=VALUE");

  CLI::App* models = app.add_subcommand("models", "List the models railopt knows");

  CLI11_PARSE(app, argc, argv);

  try {
    if (models->parsed()) {
      for (const auto& name : railopt::runner::ModelNames()) {
        const auto model = railopt::runner::MakeModel(name);
        std::printf("%-22s %s\n", name.c_str(), std::string(model->description()).c_str());
      }
      return railopt::runner::kExitSuccess;
    }
    if (keys->parsed()) {
      const auto study = railopt::runner::LoadModelStudy(study_path);
      const auto resolved = railopt::runner::Resolve(study, Overrides(sets));
      std::cout << railopt::runner::KeysListing(resolved);
      return railopt::runner::kExitSuccess;
    }
    if (report->parsed()) {
      railopt::runner::WriteReport(directory, railopt::runner::ReportOptions{});
      std::cerr << "railopt: wrote " << directory << "/report.html\n";
      return railopt::runner::kExitSuccess;
    }
    if (cases->parsed()) {
      const auto reader = railopt::runner::CaseReader::Open(directory);
      std::cout << railopt::runner::CasesTable(reader->Cases(where), csv);
      return railopt::runner::kExitSuccess;
    }
    railopt::runner::InstallStopHandlers();
    railopt::runner::RunOptions options;
    options.show_progress = !quiet;
    if (resume->parsed()) {
      const auto metadata = railopt::runner::CaseReader::Open(directory)->metadata();
      options.override_texts = Lines(metadata.overrides);
      options.overrides = Overrides(options.override_texts);
      options.threads = threads > 0 ? threads : metadata.threads;
      options.out_dir = directory;
      options.resume = true;
      const auto result = railopt::runner::RunStudy(metadata.study_path, options);
      return Report(result, directory, "railopt resume " + directory, json);
    }
    options.overrides = Overrides(sets);
    options.override_texts = sets;
    options.record_tables =
        !out_dir.empty() && (traces || railopt::runner::StudyKind(study_path) == "evaluate");
    options.threads = threads;
    options.out_dir = out_dir;
    options.overwrite = overwrite;
    options.max_wall_time_s = max_time;
    const auto result = railopt::runner::RunStudy(study_path, options);
    return Report(result, out_dir,
                  "railopt run " + study_path + (out_dir.empty() ? "" : " --out " + out_dir), json);
  } catch (const railopt::UserError& error) {
    std::cerr << "railopt: error: " << error.what() << "\n";
    return railopt::runner::kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "railopt: unexpected error: " << error.what() << "\n";
    return railopt::runner::kExitUnexpected;
  }
}
