// railopt command line. Parses arguments and calls the study runner; holds no
// logic of its own. Exit codes: runner::ExitCode (include/railopt/runner/study/run.h, docs/cli.md).
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/model/model_registry.h>
#include <railopt/runner/base/version_info.h>
#include <railopt/runner/cluster/distributed.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/record/recording_problem.h>
#include <railopt/runner/report/report.h>
#include <railopt/runner/study/case_listing.h>
#include <railopt/runner/study/listings.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_command.h>
#include <railopt/runner/study/study_file.h>
#include <railopt/runner/study/study_kind.h>
#ifdef HAVE_RAILOPT_SERVE
#include <railopt/runner/serve/server.h>
#endif

namespace {

std::vector<railopt::runner::Assignment> Overrides(const std::vector<std::string>& sets) {
  std::vector<railopt::runner::Assignment> overrides;
  for (const auto& text : sets) overrides.push_back(railopt::runner::ParseOverride(text));
  return overrides;
}

// The result on stdout: the JSON document with --json, else the text. stderr
// holds progress (unless --quiet) and errors only (docs/cli.md, "Output").
int Report(const railopt::runner::StudyOutcome& outcome, bool json) {
  if (json) {
    std::cout << railopt::runner::ToJson(outcome.result).dump(2) << "\n";
  } else {
    std::cout << railopt::runner::HumanReport(outcome.result);
  }
  return outcome.exit_code;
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
  std::vector<std::string> folders;  // serve
  std::string host = "127.0.0.1";
  int port = 8765;
};

struct Commands {
  CLI::App* run;
  CLI::App* resume;
  CLI::App* cases;
  CLI::App* report;
  CLI::App* keys;
  CLI::App* models;
  CLI::App* serve = nullptr;  // nullptr: built without cpp-httplib
};

CLI::App* AddRun(CLI::App& app, Arguments& a) {
  CLI::App* run = app.add_subcommand("run", "Run a study file");
  run->add_option("study", a.study_path, "Study file (TOML)")->required();
  run->add_option("--set", a.sets, "Override a parameter: KEY=VALUE (dotted TOML path)");
  run->add_option("--out", a.out_dir, "Output folder: results, reports and the case database");
  run->add_flag("--json", a.json, "Print one JSON document on stdout (progress on stderr)");
  run->add_option("--threads", a.threads, "Worker threads (default: all cores)")
      ->check(NonNegative());
  run->add_flag("--overwrite", a.overwrite, "Replace a study already recorded in --out");
  run->add_option("--max-time", a.max_time, "Wall-time budget in seconds (design studies)")
      ->check(NonNegative());
  run->add_flag("--quiet", a.quiet, "Nothing but errors on stderr");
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
  c.resume->add_flag("--json", a.json, "Print one JSON document on stdout (progress on stderr)");
  c.resume->add_option("--threads", a.threads, "Worker threads (default: as recorded)")
      ->check(NonNegative());
  c.resume->add_flag("--quiet", a.quiet, "Nothing but errors on stderr");
  c.cases = app.add_subcommand("cases", "Query the recorded cases of a study folder");
  c.cases->add_option("dir", a.directory, "The study's output folder")->required();
  c.cases->add_option("--where", a.where,
                      "SQL condition over id, status, reason and every input and metric by name");
  c.cases->add_flag("--csv", a.csv, "CSV on stdout");
  c.cases->add_flag("--json", a.json, "One JSON document on stdout")->excludes("--csv");
  c.report = app.add_subcommand("report", "Write DIR/report.html for a study folder");
  c.report->add_option("dir", a.directory, "The study's output folder")->required();
  c.keys = app.add_subcommand("keys", "List every settable key of a model study");
  c.keys->add_option("study", a.study_path, "Model study file (TOML)")->required();
  c.keys->add_option("--set", a.sets, "Override a parameter: KEY=VALUE");
  c.keys->add_flag("--json", a.json, "One JSON document on stdout");
  c.models = app.add_subcommand("models", "List the models railopt knows");
  c.models->add_flag("--json", a.json, "One JSON document on stdout");
#ifdef HAVE_RAILOPT_SERVE
  c.serve = app.add_subcommand("serve", "A read-only web dashboard over study folders");
  c.serve->add_option("dirs", a.folders, "Folders to search for studies (default: .)");
  c.serve->add_option("--host", a.host, "Interface (not loopback: an access token is required)");
  c.serve->add_option("--port", a.port, "Port (default 8765)");
#endif
  return c;
}

// The commands that read and print, and run nothing.
int Inspect(const Commands& c, const Arguments& a) {
  namespace runner = railopt::runner;
  if (c.models->parsed()) {
    std::cout << (a.json ? runner::ModelsJson().dump(2) + "\n" : runner::ModelsListing());
  } else if (c.keys->parsed()) {
    const auto resolved =
        runner::Resolve(runner::LoadModelStudy(a.study_path, "`keys`"), Overrides(a.sets));
    std::cout << (a.json ? runner::KeysJson(resolved).dump(2) + "\n"
                         : runner::KeysListing(resolved));
  } else if (c.report->parsed()) {
    runner::WriteReport(a.directory, runner::ReportOptions{});
    std::cerr << "railopt: wrote " << a.directory << "/report.html\n";
  } else {
    const auto reader = runner::CaseReader::Open(a.directory);
    const runner::CaseSource cases = runner::CasesOf(*reader, a.where);
    if (a.json)
      runner::WriteCasesJson(cases, std::cout);
    else
      runner::WriteCasesTable(cases, a.csv, std::cout);
  }
  return runner::kExitSuccess;
}

int Resume(const Arguments& a) {
  return Report(railopt::runner::ResumeStudyCommand(a.directory, a.threads, a.quiet), a.json);
}

int Run(const Arguments& a) {
  railopt::runner::RunRequest request;
  request.study_path = a.study_path;
  request.sets = a.sets;
  request.out_dir = a.out_dir;
  request.threads = a.threads;
  request.overwrite = a.overwrite;
  request.max_time_s = a.max_time;
  request.quiet = a.quiet;
  request.traces = a.traces;
  return Report(railopt::runner::RunStudyCommand(request), a.json);
}

// Runs the parsed command (rank 0 of a distributed run: with the workers
// serving its studies' evaluations).
int Execute(const Commands& commands, const Arguments& arguments,
            railopt::runner::DistributedRun* distributed) {
  try {
    if (distributed != nullptr) distributed->Activate();
    if (commands.run->parsed() || commands.resume->parsed()) {
      railopt::runner::InstallStopHandlers();
      return commands.run->parsed() ? Run(arguments) : Resume(arguments);
    }
#ifdef HAVE_RAILOPT_SERVE
    if (commands.serve->parsed()) {
      return railopt::runner::serve::ServeCommand(
          {arguments.folders.empty() ? std::vector<std::string>{"."} : arguments.folders,
           arguments.host, arguments.port, ""});
    }
#endif
    return Inspect(commands, arguments);
  } catch (const railopt::UserError& error) {
    std::cerr << "railopt: error: " << error.what() << "\n";
    return railopt::runner::kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "railopt: unexpected error: " << error.what() << "\n";
    return railopt::runner::kExitUnexpected;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Under an MPI launcher: MPI starts first (it may rewrite argv).
  std::unique_ptr<railopt::runner::DistributedRun> distributed;
  try {
    distributed = railopt::runner::DistributedRun::Start(&argc, &argv);
  } catch (const railopt::UserError& error) {
    std::cerr << "railopt: error: " << error.what() << "\n";
    return railopt::runner::kExitBadInput;
  }
  // Every rank parses the same command line; rank 0 alone speaks.
  const bool speaks = distributed == nullptr || !distributed->is_worker();
  CLI::App app{"railopt: design engine for active lateral suspensions of rail vehicles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", railopt::runner::VersionString(),
                       "Print the version and git revision, and exit");
  Arguments arguments;
  const Commands commands = AddCommands(app, arguments);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help is a "parse error" of code 0: the help text, exit 0.
    if (error.get_exit_code() == 0) return speaks ? app.exit(error) : 0;
    // Bad input like any other (exit 2, one line), not CLI11's own codes.
    if (speaks) std::cerr << "railopt: error: " << error.what() << " (railopt --help)\n";
    return railopt::runner::kExitBadInput;
  }
  if (!speaks) return distributed->Serve(arguments.threads);
  const int code = Execute(commands, arguments, distributed.get());
  if (distributed != nullptr) distributed->Finish(code);
  return code;
}
