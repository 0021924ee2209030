// End-to-end: the railopt binary as users' scripts call it.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/study_kind.h>

namespace railopt {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::TempDir;

struct Outcome {
  int exit_code;
  std::string out;
  std::string err;
};

// `environment`: NAME=VALUE words before the command, as a shell takes them.
Outcome RunCli(const std::string& arguments, const TempDir& dir,
               const std::string& environment = "") {
  const std::string err_file = dir.path() + "/stderr.txt";
  const std::string command = "cd " + dir.path() + " && " + environment + " " +
                              std::string(RAILOPT_BINARY) + " " + arguments + " 2>" + err_file;
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    outcome.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  FILE* err = fopen(err_file.c_str(), "r");
  while (err && (n = fread(buffer.data(), 1, buffer.size(), err)) > 0)
    outcome.err.append(buffer.data(), n);
  if (err) fclose(err);
  return outcome;
}

TEST(Cli, JsonOnStdoutHasTheContractShape) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto outcome = RunCli("run " + path + " --json --set oscillator.damping=400", dir);
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  const auto json = nlohmann::json::parse(outcome.out);  // stdout is one JSON document only
  ASSERT_TRUE(json["cases"].is_array());
  const auto& first = json["cases"][0];
  EXPECT_TRUE(first["name"].is_string());
  EXPECT_TRUE(first["inputs"].is_object());
  EXPECT_TRUE(first["metrics"].is_object());
  EXPECT_EQ(first["inputs"]["oscillator.damping"], 400.0);
  EXPECT_GT(first["metrics"]["rms_displacement_in"].get<double>(), 0.0);
}

TEST(Cli, BadInputExitsWithTwoAndNamesFileLineKeyAndPrintsNoResult) {
  TempDir dir;
  std::string text = kOscillatorStudy;
  text.replace(text.find("mass = 1200.0"), 13, "mass = -1.0");
  const auto path = dir.Write("osc.toml", text);
  const auto outcome = RunCli("run " + path + " --json", dir);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_TRUE(outcome.out.empty()) << outcome.out;
  EXPECT_NE(outcome.err.find(path + ":7: key 'oscillator.mass'"), std::string::npos) << outcome.err;
}

TEST(Cli, UnknownSetKeyExitsWithTwo) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto outcome = RunCli("run " + path + " --set oscillator.nope=1", dir);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(outcome.err.find("key 'oscillator.nope': unknown key"), std::string::npos)
      << outcome.err;
}

TEST(Cli, KneeVerificationOfAnOptimizeStudyExitsWithTwoInOneLine) {
  TempDir dir;
  const auto path = railopt::testing::WriteOscillatorStudy(
      dir, "opt.toml",
      railopt::testing::OscillatorOptimize("", 10.0, 1, 50) +
          "[verify]\nmodel = \"osc.toml\"\ndesigns = \"knee\"\n");
  const auto outcome = RunCli("run " + path, dir);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(outcome.err.find(path + ":21: key 'verify.designs'"), std::string::npos) << outcome.err;
  EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << outcome.err;
}

TEST(Cli, BadFrontVerificationKeysExitWithTwoNamingTheKey) {
  TempDir dir;
  const std::string pareto =
      railopt::testing::OscillatorPareto("nsga2", "", "") + "[verify]\nmodel = \"osc.toml\"\n";
  for (const auto& [lines, key] :
       {std::pair{"designs = \"every-2th\"\n", "verify.designs"},
        {"ride_tolerance = -1.0\n", "verify.ride_tolerance"},
        {"refine = true\n", "verify.refine"},  // no [objectives] reference_point
        {"duration_min = 10.0\n", "verify.duration_min"}}) {
    const auto path = railopt::testing::WriteOscillatorStudy(dir, "pareto.toml", pareto + lines);
    const auto outcome = RunCli("run " + path + " --json", dir);
    EXPECT_EQ(outcome.exit_code, 2) << key;
    EXPECT_TRUE(outcome.out.empty()) << outcome.out;
    EXPECT_NE(outcome.err.find(path + ":"), std::string::npos) << outcome.err;
    EXPECT_NE(outcome.err.find("key '" + std::string(key) + "'"), std::string::npos) << outcome.err;
  }
}

TEST(Cli, KeysListsEveryKeyWithValueAndUnit) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto outcome = RunCli("keys " + path, dir);
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_NE(outcome.out.find("oscillator.mass"), std::string::npos);
  EXPECT_NE(outcome.out.find("slug"), std::string::npos);
  EXPECT_NE(outcome.out.find("lb-s/in"), std::string::npos);
}

TEST(Cli, OutWritesResultFiles) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto outcome = RunCli("run " + path + " --out " + dir.path() + "/out", dir);
  ASSERT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_TRUE(std::filesystem::exists(dir.path() + "/out/osc.json"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() + "/out/osc-metrics.csv"));
}

// Results that cannot be written (here the --out folder cannot be created; a
// full disk is the same path) lose nothing: the result is printed, the summary
// says why, and the exit code is 4 (docs/cli.md), not 2.
TEST(Cli, OutputsThatCannotBeWrittenExitWithFourAndThePrintedResult) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  dir.Write("afile", "not a folder");
  const auto outcome = RunCli("run " + path + " --json --out " + dir.path() + "/afile/out", dir);
  ASSERT_EQ(outcome.exit_code, 4) << outcome.err;
  const auto json = nlohmann::json::parse(outcome.out);
  ASSERT_EQ(json["cases"].size(), 1u);
  EXPECT_NE(json["summary"]["recorder_error"].get<std::string>().find("afile/out"),
            std::string::npos);
}

// A command-line error is bad input like any other: exit 2 and one line on
// stderr, whatever the parser's own code for it; --help is not an error.
TEST(Cli, CommandLineErrorsExitWithTwoAndHelpWithZero) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const std::vector<std::string> errors = {"run " + path + " --no-such-flag", "run",
                                           "run " + path + " --threads many", "no-such-command",
                                           ""};
  for (const std::string& arguments : errors) {
    const auto outcome = RunCli(arguments, dir);
    EXPECT_EQ(outcome.exit_code, 2) << arguments << ": " << outcome.err;
    EXPECT_TRUE(outcome.out.empty()) << arguments;
    EXPECT_EQ(std::count(outcome.err.begin(), outcome.err.end(), '\n'), 1) << outcome.err;
    EXPECT_EQ(outcome.err.rfind("railopt: error: ", 0), 0u) << outcome.err;
  }
  const auto help = RunCli("--help", dir);
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("run"), std::string::npos);
  EXPECT_EQ(RunCli("run --help", dir).exit_code, 0);
}

TEST(Cli, FailedCaseExitsWithOne) {
  TempDir dir;
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto outcome = RunCli("run " + path + " --json --set oscillator.damping=-1", dir);
  EXPECT_EQ(outcome.exit_code, 1);
  const auto json = nlohmann::json::parse(outcome.out);
  EXPECT_EQ(json["cases"][0]["status"], "unstable");
}

TEST(Cli, VersionNamesTheVersionAndRevisionAndExitsZero) {
  TempDir dir;
  const auto outcome = RunCli("--version", dir);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.err;
  EXPECT_EQ(outcome.out.rfind("railopt 0.2.", 0), 0u) << outcome.out;
  EXPECT_NE(outcome.out.find(" ("), std::string::npos) << outcome.out;
}

// Every --json document is stamped with the version and the format version.
void ExpectStamped(const nlohmann::json& document) {
  EXPECT_EQ(document["railopt_version"].get<std::string>().rfind("0.2.", 0), 0u);
  EXPECT_EQ(document["format_version"], 1);
}

TEST(Cli, ModelsAndKeysAsJson) {
  TempDir dir;
  const auto models = RunCli("models --json", dir);
  ASSERT_EQ(models.exit_code, 0) << models.err;
  const auto listed = nlohmann::json::parse(models.out);
  ExpectStamped(listed);
  const auto& entries = listed["models"];
  EXPECT_TRUE(std::any_of(entries.begin(), entries.end(),
                          [](const auto& m) { return m["name"] == "vehicle"; }));
  const auto path = dir.Write("osc.toml", kOscillatorStudy);
  const auto keys = RunCli("keys " + path + " --json --set oscillator.damping=400", dir);
  ASSERT_EQ(keys.exit_code, 0) << keys.err;
  const auto document = nlohmann::json::parse(keys.out);
  ExpectStamped(document);
  const auto& all = document["keys"];
  const auto damping = std::find_if(all.begin(), all.end(),
                                    [](const auto& k) { return k["key"] == "oscillator.damping"; });
  ASSERT_NE(damping, all.end());
  EXPECT_EQ((*damping)["value"], 400.0);
  EXPECT_EQ((*damping)["unit"], "lb-s/in");
  EXPECT_EQ((*damping)["source"].get<std::string>().rfind("<command line", 0), 0u);
  for (const char* field : {"range", "description"}) EXPECT_TRUE((*damping)[field].is_string());
}

TEST(Cli, RunAndCasesAsJsonAreStampedAndAgree) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  const auto path = dir.Write("sweep.toml", railopt::testing::OscillatorGridSweep(3, 2));
  const auto run = RunCli("run " + path + " --json --quiet --out " + dir.path() + "/s", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;  // a failed design is a failed point, not a failed sweep
  ExpectStamped(nlohmann::json::parse(run.out));
  const auto cases = RunCli("cases " + dir.path() + "/s --json", dir);
  ASSERT_EQ(cases.exit_code, 0) << cases.err;
  const auto document = nlohmann::json::parse(cases.out);
  ExpectStamped(document);
  ASSERT_EQ(document["cases"].size(), 6u);
  for (const auto& c : document["cases"]) {
    const bool negative = c["inputs"]["oscillator.damping"].get<double>() < 0.0;
    EXPECT_EQ(c["status"], negative ? "unstable" : "ok");
    if (!negative) {
      EXPECT_GT(c["metrics"]["rms_displacement_in"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(RunCli("cases " + dir.path() + "/s --json --csv", dir).exit_code, 2);
}

// Quiet means quiet: with --json --quiet stderr is empty; with --json alone
// it holds progress lines only (the result is the JSON document on stdout).
TEST(Cli, JsonQuietLeavesStderrEmptyAndJsonAloneOnlyProgress) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  const auto path = dir.Write("front.toml", railopt::testing::OscillatorPareto("nsga2", "", ""));
  const auto quiet = RunCli("run " + path + " --json --quiet", dir);
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.size(), 0u) << quiet.err;
  EXPECT_TRUE(nlohmann::json::parse(quiet.out).contains("summary"));
  const auto progress = RunCli("run " + path + " --json", dir);
  ASSERT_EQ(progress.exit_code, 0) << progress.err;
  std::istringstream lines(progress.err);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("[railopt] ", 0), 0u) << "not a progress line: " << line;
  const auto text = RunCli("run " + path + " --quiet", dir);
  EXPECT_EQ(text.err.size(), 0u) << text.err;
  EXPECT_NE(text.out.find("rms_displacement_in"), std::string::npos);
}

// --set reaches the study's own tables as well as the model's keys.
TEST(Cli, SetReachesStudyKeysWithTheSameErrorsForUnknownOnes) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  const auto path = dir.Write("front.toml", railopt::testing::OscillatorPareto("nsga2", "", ""));
  const auto run = RunCli("run " + path +
                              " --json --quiet --set optimizer.max_evaluations=60 --set "
                              "optimizer.seed=5 --set oscillator.mass=1000",
                          dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto document = nlohmann::json::parse(run.out);
  EXPECT_LE(document["summary"]["evaluations"].get<long>(), 60) << document["summary"].dump();
  const auto seeded =
      RunCli("run " + path + " --json --quiet --set optimizer.max_evaluations=60", dir);
  ASSERT_EQ(seeded.exit_code, 0) << seeded.err;
  EXPECT_NE(nlohmann::json::parse(seeded.out)["cases"].dump(), document["cases"].dump())
      << "another seed (and mass) gives other designs";
  const auto unknown = RunCli("run " + path + " --set optimizer.sed=2", dir);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("optimizer.sed"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("unknown key"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("<command line --set optimizer.sed=2>"), std::string::npos)
      << unknown.err;
}

TEST(Cli, ADesignStudyWhereAModelStudyIsExpectedSaysSo) {
  TempDir dir;
  dir.Write("osc.toml", kOscillatorStudy);
  const auto path = dir.Write("front.toml", railopt::testing::OscillatorPareto("nsga2", "", ""));
  const auto keys = RunCli("keys " + path, dir);
  EXPECT_EQ(keys.exit_code, 2);
  EXPECT_NE(keys.err.find(path + " is a pareto study; `keys` takes a model study such as its "
                                 "model, osc.toml"),
            std::string::npos)
      << keys.err;
}

TEST(Cli, ABareStudyNameIsFoundAmongTheInstalledStudies) {
  TempDir dir;
  dir.Write("share/studies/osc.toml", kOscillatorStudy);
  const auto run = RunCli("run osc --json --quiet", dir);  // not in ./studies
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("file not found"), std::string::npos) << run.err;
  const auto found =
      RunCli("run osc --json --quiet", dir, "RAILOPT_DATA_DIR=" + dir.path() + "/share");
  ASSERT_EQ(found.exit_code, 0) << found.err;
  EXPECT_GT(
      nlohmann::json::parse(found.out)["cases"][0]["metrics"]["rms_displacement_in"].get<double>(),
      0.0);
}

// The text output keeps a long summary entry (the step check's rows) to one
// short line; --json has it whole.
TEST(Cli, TheTextSummaryShortensALongEntry) {
  runner::StudyResult result;
  result.kind = runner::FindStudyKind("pareto");
  ASSERT_NE(result.kind, nullptr);
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 100; ++i) rows.push_back({{"design", i}, {"error_pct", 0.01 * i}});
  (*result.summary)["step_check"] = {{"key", "sim.dt"}, {"passed", true}, {"rows", rows}};
  const std::string text = runner::HumanReport(result);
  const size_t at = text.find("step_check: ");
  ASSERT_NE(at, std::string::npos) << text;
  const std::string line = text.substr(at, text.find('\n', at) - at);
  EXPECT_LT(line.size(), 200u) << line;
  EXPECT_NE(line.find("rows: (100 entries: --json)"), std::string::npos) << line;
  EXPECT_NE(line.find("key: \"sim.dt\""), std::string::npos) << line;
}

// studies/vehicle.toml, with a.b=c settings for --set.
std::string VehicleRun(const std::vector<std::string>& sets) {
  std::string command = "run " + std::string(RAILOPT_SOURCE_DIR) + "/studies/vehicle.toml";
  for (const auto& s : sets) command += " --set " + s;
  return command;
}

// The rows of a CSV without quoted commas, the header first.
std::vector<std::vector<std::string>> CsvRows(const std::string& csv) {
  std::istringstream lines(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

size_t CsvColumn(const std::vector<std::vector<std::string>>& rows, const std::string& column) {
  const auto& header = rows.at(0);
  const auto at = std::find(header.begin(), header.end(), column);
  EXPECT_NE(at, header.end()) << column;
  return static_cast<size_t>(at - header.begin());
}

// The cell of `column` in row `row` (1: the first after the header).
std::string CsvCell(const std::string& csv, size_t row, const std::string& column) {
  const auto rows = CsvRows(csv);
  const size_t index = CsvColumn(rows, column);
  return index < rows.at(row).size() ? rows.at(row)[index] : "";
}

// The row whose `column` holds `value` (0: none).
size_t CsvRowWhere(const std::string& csv, const std::string& column, const std::string& value) {
  const auto rows = CsvRows(csv);
  const size_t index = CsvColumn(rows, column);
  for (size_t r = 1; r < rows.size(); ++r)
    if (index < rows[r].size() && rows[r][index] == value) return r;
  ADD_FAILURE() << "no row with " << column << " = " << value;
  return 0;
}

// Not computed by the configuration: null in JSON, an empty CSV cell, "n/a" in
// the text and the HTML report; the configuration that computes it gives numbers.
TEST(Cli, AMetricTheConfigurationDoesNotComputeIsNullEmptyAndNotApplicable) {
  TempDir dir;
  const std::vector<std::string> absent = {"critical_speed_mph", "actuator_bandwidth_hz",
                                           "avg_flow_lbm_s", "compressor_power_hp"};
  const std::string ideal =
      VehicleRun({"control.law=local", "solver.compute_critical_speed=false"});
  const auto run = RunCli(ideal + " --json --quiet --out " + dir.path() + "/e", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto metrics = nlohmann::json::parse(run.out)["cases"][0]["metrics"];
  for (const auto& m : absent) EXPECT_TRUE(metrics.at(m).is_null()) << m;
  EXPECT_GT(metrics.at("rms_front_accel_g").get<double>(), 0.0);
  const std::string csv = railopt::testing::ReadText(dir.path() + "/e/vehicle-metrics.csv");
  for (const auto& m : absent) EXPECT_EQ(CsvCell(csv, 1, m), "") << m;
  EXPECT_NE(CsvCell(csv, 1, "rms_front_accel_g"), "");
  const auto text = RunCli(ideal + " --quiet", dir);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  for (const auto& m : absent) {
    const std::regex row("\\n  " + m + " +n/a\\n");
    EXPECT_TRUE(std::regex_search(text.out, row)) << m << "\n" << text.out;
  }
  ASSERT_EQ(RunCli("report " + dir.path() + "/e", dir).exit_code, 0);
  const std::string html = railopt::testing::ReadText(dir.path() + "/e/report.html");
  EXPECT_NE(html.find("<code>critical_speed_mph</code></td><td class=\"num\">n/a</td>"),
            std::string::npos);

  const auto computed = RunCli(VehicleRun({"control.law=local", "actuator.dynamics=pneumatic",
                                           "solver.compute_critical_speed=true"}) +
                                   " --json --quiet",
                               dir);
  ASSERT_EQ(computed.exit_code, 0) << computed.err;
  const auto numbers = nlohmann::json::parse(computed.out)["cases"][0]["metrics"];
  for (const auto& m : absent) EXPECT_GT(numbers.at(m).get<double>(), 0.0) << m;
}

// A pareto study against compressor power with an ideal actuator would
// optimize a constant: refused when parsed (exit 2, nothing run or written),
// naming the metric and the key that computes it.
TEST(Cli, AGoalOnAMetricTheConfigurationDoesNotComputeExitsWithTwo) {
  TempDir dir;
  auto head = [](const std::string& kind) {
    return "[study]\nkind = \"" + kind + "\"\nmodel = \"" + std::string(RAILOPT_SOURCE_DIR) +
           "/studies/vehicle.toml\"\nset = { \"control.law\" = \"local\", " +
           "\"solver.compute_critical_speed\" = false }\n[[variables]]\nkey = " +
           "\"control.cv\"\nlower = 0.0\nupper = 30000.0\n";
  };
  const auto pareto =
      dir.Write("pareto.toml", head("pareto") +
                                   "[objectives]\nmetrics = [\"iso2631_wd_rms_front_m_s2\", "
                                   "\"compressor_power_hp\"]\n");
  const auto refused = RunCli("run " + pareto + " --json --out " + dir.path() + "/p", dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(refused.out.empty()) << refused.out;
  EXPECT_NE(refused.err.find("pareto.toml"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("objective `compressor_power_hp` is not computed by this "
                             "configuration: set actuator.dynamics = \"pneumatic\""),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/p"));
  const auto optimize = dir.Write(
      "optimize.toml", head("optimize") +
                           "[objective]\nterms = [{ metric = \"rms_front_accel_g\" }]\n"
                           "[[constraints]]\nmetric = \"critical_speed_mph\"\nmin = 132.0\n"
                           "[optimizer]\nmax_evaluations = 3\n");
  const auto constraint = RunCli("run " + optimize, dir);
  EXPECT_EQ(constraint.exit_code, 2);
  EXPECT_NE(constraint.err.find("constraint `critical_speed_mph` is not computed by this "
                                "configuration: set solver.compute_critical_speed = true"),
            std::string::npos)
      << constraint.err;
  // With the key set, the same study runs.
  EXPECT_EQ(RunCli("run " + optimize + " --quiet --set solver.compute_critical_speed=true", dir)
                .exit_code,
            0);
}

// Rewrites every absent metric (NaN) of the case database's metric blobs
// (little-endian doubles, docs/recorder.md) as 0.
void ZeroAbsentMetrics(const std::string& database) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(database.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* read = nullptr;
  sqlite3_stmt* write = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT id, metrics FROM cases", -1, &read, nullptr), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_prepare_v2(db, "UPDATE cases SET metrics = ?2 WHERE id = ?1", -1, &write, nullptr),
      SQLITE_OK);
  std::vector<std::pair<sqlite3_int64, std::vector<double>>> rows;
  while (sqlite3_step(read) == SQLITE_ROW) {
    const auto* bytes = static_cast<const char*>(sqlite3_column_blob(read, 1));
    std::vector<double> values(static_cast<size_t>(sqlite3_column_bytes(read, 1)) / 8);
    if (!values.empty()) std::memcpy(values.data(), bytes, 8 * values.size());  // x86: LE
    for (double& v : values) v = std::isnan(v) ? 0.0 : v;
    rows.emplace_back(sqlite3_column_int64(read, 0), std::move(values));
  }
  for (const auto& [id, values] : rows) {
    sqlite3_bind_int64(write, 1, id);
    sqlite3_bind_blob(write, 2, values.data(), static_cast<int>(8 * values.size()),
                      SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(write), SQLITE_DONE);
    sqlite3_reset(write);
  }
  sqlite3_finalize(read);
  sqlite3_finalize(write);
  sqlite3_close(db);
}

// A sweep's recorded cases: an absent metric is an empty CSV cell and "n/a" in
// the table, while a failed case keeps its status and reason. A database an
// older railopt wrote, with 0 where the metric was not computed, still reads,
// reports and resumes.
TEST(Cli, RecordedCasesLeaveAbsentMetricsEmptyAndOldDatabasesWithZeroStillRead) {
  TempDir dir;
  const auto path = dir.Write(
      "sweep.toml", "[study]\nkind = \"sweep\"\nmodel = \"" + std::string(RAILOPT_SOURCE_DIR) +
                        "/studies/vehicle.toml\"\nset = { \"solver.compute_critical_speed\" = "
                        "false }\n[[variables]]\nkey = \"operation.speed_mph\"\nlower = 100.0\n"
                        "upper = 400.0\nlevels = 2\n");  // 400 mph: above the critical speed
  const std::string out = dir.path() + "/s";
  ASSERT_EQ(RunCli("run " + path + " --quiet --out " + out, dir).exit_code, 0);
  const auto csv = RunCli("cases " + out + " --csv", dir);
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  // The threads record the two cases in either order.
  const size_t ok = CsvRowWhere(csv.out, "operation.speed_mph", "100");
  const size_t unstable = CsvRowWhere(csv.out, "operation.speed_mph", "400");
  ASSERT_TRUE(ok > 0 && unstable > 0);
  EXPECT_EQ(CsvCell(csv.out, ok, "status"), "ok");
  EXPECT_EQ(CsvCell(csv.out, ok, "critical_speed_mph"), "");
  EXPECT_NE(CsvCell(csv.out, ok, "rms_front_accel_g"), "");
  EXPECT_EQ(CsvCell(csv.out, unstable, "status"), "unstable");
  EXPECT_NE(CsvCell(csv.out, unstable, "reason"), "");
  const auto table = RunCli("cases " + out, dir);
  EXPECT_NE(table.out.find("n/a"), std::string::npos) << table.out;

  // What an older railopt recorded: 0 in place of every absent metric.
  ZeroAbsentMetrics(out + "/cases.sqlite");
  const auto old = RunCli("cases " + out + " --csv", dir);
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_EQ(CsvCell(old.out, ok, "critical_speed_mph"), "0");
  EXPECT_EQ(RunCli("report " + out, dir).exit_code, 0);
  const auto resumed = RunCli("resume " + out + " --json --quiet", dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(resumed.out)["summary"]["replayed_evaluations"], 2);
}

}  // namespace
}  // namespace railopt
