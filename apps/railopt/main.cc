// railopt command line. Parses arguments and calls the study runner; holds no
// logic of its own. Exit codes: runner::ExitCode (runner/run.h, docs/cli.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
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
#include "runner/study_kind.h"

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

int Report(railopt::runner::StudyResult& result, const std::string& out_dir,
           const std::string& command, bool json) {
  if (!out_dir.empty()) railopt::runner::WriteStudyOutputs(&result, out_dir, command);
  if (json) {
    std::cout << railopt::runner::ToJson(result).dump(2) << "\n";
    std::cerr << railopt::runner::HumanReport(result);
  } else {
    std::cout << railopt::runner::HumanReport(result);
  }
  return railopt::runner::StudyExitCode(result, railopt::runner::StopRequested());
}

// A number >= 0. (CLI11's NonNegativeNumber names the whole range of a double
// in its message.)
CLI::Validator NonNegative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(value >= 0.0)) {
          return "expected a number >= 0, got '" + text + "'";
        }
        return {};
      },
      "NUMBER >= 0");
}

// Everything the command line can set.
struct Arguments {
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
};

struct Commands {
  CLI::App* run;
  CLI::App* resume;
  CLI::App* cases;
  CLI::App* report;
  CLI::App* keys;
  CLI::App* models;
};

CLI::App* AddRun(CLI::App& app, Arguments& a) {
  CLI::App* run = app.add_subcommand("run", "Run a study file");
  run->add_option("study", a.study_path, "Study file (TOML)")->required();
  run->add_option("--set", a.sets, "Override a parameter: KEY=VALUE (dotted TOML path)");
  run->add_option("--out", a.out_dir, "Output folder: results, reports and the case database");
  run->add_flag("--json", a.json, "Print one JSON document on stdout, logs on stderr");
  run->add_option("--threads", a.threads, "Worker threads (default: all cores)")
      ->check(NonNegative());
  run->add_flag("--overwrite", a.overwrite, "Replace a study already recorded in --out");
  run->add_option("--max-time", a.max_time, "Wall-time budget in seconds (design studies)")
      ->check(NonNegative());
  run->add_flag("--quiet", a.quiet, "No progress lines on stderr");
  run->add_flag("--traces", a.traces,
                "Write time traces and spectra CSVs into --out for every case (default: only "
                "for a single-evaluation study)");
  return run;
}

Commands AddCommands(CLI::App& app, Arguments& a) {
  Commands c;
  c.run = AddRun(app, a);
  c.resume = app.add_subcommand("resume", "Continue an interrupted study from its folder");
  c.resume->add_option("dir", a.directory, "The study's output folder")->required();
  c.resume->add_flag("--json", a.json, "Print one JSON document on stdout, logs on stderr");
  c.resume->add_option("--threads", a.threads, "Worker threads (default: as recorded)")
      ->check(NonNegative());
  c.resume->add_flag("--quiet", a.quiet, "No progress lines on stderr");
  c.cases = app.add_subcommand("cases", "Query the recorded cases of a study folder");
  c.cases->add_option("dir", a.directory, "The study's output folder")->required();
  c.cases->add_option("--where", a.where,
                      "SQL condition over id, status, reason and every input and metric by name");
  c.cases->add_flag("--csv", a.csv, "CSV on stdout");
  c.report = app.add_subcommand("report", "Write DIR/report.html for a study folder");
  c.report->add_option("dir", a.directory, "The study's output folder")->required();
  c.keys = app.add_subcommand("keys", "List every settable key of a model study");
  c.keys->add_option("study", a.study_path, "Model study file (TOML)")->required();
  c.keys->add_option("--set", a.sets, "Override a parameter: KEY=VALUE");
  c.models = app.add_subcommand("models", "List the models railopt knows");
  return c;
}

// The commands that read and print, and run nothing.
int Inspect(const Commands& c, const Arguments& a) {
  namespace runner = railopt::runner;
  if (c.models->parsed()) {
    for (const auto& name : runner::ModelNames()) {
      const auto model = runner::MakeModel(name);
      std::printf("%-22s %s\n", name.c_str(), std::string(model->description()).c_str());
    }
  } else if (c.keys->parsed()) {
    const auto study = runner::LoadModelStudy(a.study_path);
    std::cout << runner::KeysListing(runner::Resolve(study, Overrides(a.sets)));
  } else if (c.report->parsed()) {
    runner::WriteReport(a.directory, runner::ReportOptions{});
    std::cerr << "railopt: wrote " << a.directory << "/report.html\n";
  } else {
    const auto reader = runner::CaseReader::Open(a.directory);
    std::cout << runner::CasesTable(reader->Cases(a.where), a.csv);
  }
  return runner::kExitSuccess;
}

int Resume(const Arguments& a) {
  namespace runner = railopt::runner;
  runner::RunOptions options;
  options.show_progress = !a.quiet;
  const auto metadata = runner::CaseReader::Open(a.directory)->metadata();
  options.override_texts = Lines(metadata.overrides);
  options.overrides = Overrides(options.override_texts);
  options.threads = a.threads > 0 ? a.threads : metadata.threads;
  options.out_dir = a.directory;
  options.resume = true;
  auto result = runner::RunStudy(metadata.study_path, options);
  return Report(result, a.directory, "railopt resume " + a.directory, a.json);
}

int Run(const Arguments& a) {
  namespace runner = railopt::runner;
  runner::RunOptions options;
  options.show_progress = !a.quiet;
  options.overrides = Overrides(a.sets);
  options.override_texts = a.sets;
  options.record_tables =
      !a.out_dir.empty() && (a.traces || runner::StudyKindOf(a.study_path).is_single_evaluation());
  options.threads = a.threads;
  options.out_dir = a.out_dir;
  options.overwrite = a.overwrite;
  options.max_wall_time_s = a.max_time;
  auto result = runner::RunStudy(a.study_path, options);
  return Report(result, a.out_dir,
                "railopt run " + a.study_path + (a.out_dir.empty() ? "" : " --out " + a.out_dir),
                a.json);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"railopt: design engine for active lateral suspensions of rail vehicles"};
  app.require_subcommand(1);
  Arguments arguments;
  const Commands commands = AddCommands(app, arguments);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help is a "parse error" of code 0: the help text, exit 0.
    if (error.get_exit_code() == 0) return app.exit(error);
    // Bad input like any other (exit 2, one line), not CLI11's own codes.
    std::cerr << "railopt: error: " << error.what() << " (railopt --help)\n";
    return railopt::runner::kExitBadInput;
  }
  try {
    if (commands.run->parsed() || commands.resume->parsed()) {
      railopt::runner::InstallStopHandlers();
      return commands.run->parsed() ? Run(arguments) : Resume(arguments);
    }
    return Inspect(commands, arguments);
  } catch (const railopt::UserError& error) {
    std::cerr << "railopt: error: " << error.what() << "\n";
    return railopt::runner::kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "railopt: unexpected error: " << error.what() << "\n";
    return railopt::runner::kExitUnexpected;
  }
}
