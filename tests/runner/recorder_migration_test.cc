// The case database's numbers as binary doubles (schema version 3) and the
// migration of a database railopt d3e71c0 wrote (schema version 2, numbers as
// JSON text): read as it is, migrated when resumed, every value bit for bit.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "test_files.h"
#include <railopt/core/error.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::ReadText;
using railopt::testing::TempDir;

constexpr const char* kFixtureFolder = "/tmp/railopt-schema2-fixture";
constexpr int kFixtureCases = 64;  // 72 evaluations, 8 answered from a parent's

// RAII sqlite3 connection for the test's own SQL.
struct SqliteFile {
  explicit SqliteFile(const std::string& path) {
    EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  }
  ~SqliteFile() { sqlite3_close(db); }
  void Exec(const std::string& sql) const {
    char* message = nullptr;
    ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message), SQLITE_OK)
        << (message ? message : "") << " in " << sql.substr(0, 80);
  }
  std::string Text(const std::string& sql) const {
    sqlite3_stmt* stmt = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_text(stmt, 0) != nullptr) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    }
    sqlite3_finalize(stmt);
    return out;
  }
  sqlite3* db = nullptr;
};

// The fixture as DIR/run/cases.sqlite, the study files beside it (the Pareto
// study as the fixture recorded its text: resume checks its hash), and the
// recorded paths made DIR's. Returns the study folder.
std::string LoadFixture(const TempDir& dir) {
  dir.Write("osc.toml", kOscillatorStudy);
  std::filesystem::create_directories(dir.path() + "/run");
  const std::string sql =
      ReadText(std::string(RAILOPT_SOURCE_DIR) + "/tests/runner/data/recorder-schema2-pareto.sql");
  EXPECT_FALSE(sql.empty());
  SqliteFile db(dir.path() + "/run/cases.sqlite");
  db.Exec(sql);
  for (const char* table : {"railopt_meta", "railopt_state"}) {
    db.Exec(std::string("UPDATE ") + table + " SET value = replace(value, '" + kFixtureFolder +
            "', '" + dir.path() + "')");
  }
  const std::string study = db.Text("SELECT value FROM railopt_meta WHERE key = 'study_text'");
  EXPECT_NE(study.find("kind = \"pareto\""), std::string::npos) << study;
  dir.Write("pareto.toml", study);
  return dir.path() + "/run";
}

// What the old binary wrote for every case, parsed from the text by another
// parser than railopt's (nlohmann's; null: NaN).
struct OldCase {
  std::vector<double> point, inputs, metrics, objectives, constraints;
  std::string status;
};
std::vector<double> Parsed(const unsigned char* text) {
  std::vector<double> out;
  for (const auto& v : nlohmann::json::parse(reinterpret_cast<const char*>(text))) {
    out.push_back(v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
  }
  return out;
}
std::vector<OldCase> OldCases(const std::string& database) {
  SqliteFile db(database);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db.db,
                               "SELECT point, inputs, metrics, objectives, constraints, status"
                               " FROM cases ORDER BY id",
                               -1, &stmt, nullptr),
            SQLITE_OK);
  std::vector<OldCase> cases;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    EXPECT_EQ(sqlite3_column_type(stmt, 2), SQLITE_TEXT) << "the fixture is schema 2";
    cases.push_back({Parsed(sqlite3_column_text(stmt, 0)), Parsed(sqlite3_column_text(stmt, 1)),
                     Parsed(sqlite3_column_text(stmt, 2)), Parsed(sqlite3_column_text(stmt, 3)),
                     Parsed(sqlite3_column_text(stmt, 4)),
                     reinterpret_cast<const char*>(sqlite3_column_text(stmt, 5))});
  }
  sqlite3_finalize(stmt);
  return cases;
}

// Bit for bit (NaN equal to NaN of the same bits; -0 not +0).
bool SameDoubleBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}
std::vector<double> NamedValues(const std::vector<std::pair<std::string, double>>& named) {
  std::vector<double> out;
  for (const auto& [name, value] : named) out.push_back(value);
  return out;
}

void ExpectCaseEquals(const OldCase& old, const RecordedCase& c) {
  EXPECT_TRUE(SameDoubleBits(old.point, c.point)) << "case " << c.id;
  EXPECT_TRUE(SameDoubleBits(old.inputs, NamedValues(c.inputs))) << "case " << c.id;
  EXPECT_TRUE(SameDoubleBits(old.metrics, c.metrics.values())) << "case " << c.id;
  EXPECT_TRUE(SameDoubleBits(old.objectives, c.objectives)) << "case " << c.id;
  EXPECT_TRUE(SameDoubleBits(old.constraints, c.constraints)) << "case " << c.id;
  EXPECT_EQ(old.status, ToString(c.status)) << "case " << c.id;
}

TEST(RecorderSchema2, AnOldDatabaseReadsAsItIsAndIsNotChanged) {
  TempDir dir;
  const std::string run = LoadFixture(dir);
  const std::string database = run + "/cases.sqlite";
  const std::vector<OldCase> old = OldCases(database);
  ASSERT_EQ(old.size(), static_cast<size_t>(kFixtureCases));
  const std::string bytes_before = ReadText(database);
  const auto reader = CaseReader::OpenToRead(run);
  const std::vector<RecordedCase> cases = reader->Cases();
  ASSERT_EQ(cases.size(), old.size());
  for (size_t i = 0; i < cases.size(); ++i) ExpectCaseEquals(old[i], cases[i]);
  // The old view (json_extract) answers a condition.
  size_t low_damping = 0;
  for (const auto& c : old) low_damping += !c.metrics.empty() && c.metrics[3] < 0.1;
  EXPECT_GT(low_damping, 0u);
  EXPECT_EQ(reader->Cases("damping_ratio < 0.1").size(), low_damping);
  EXPECT_EQ(reader->Outcomes(0, 1000).size(), old.size());
  EXPECT_EQ(ReadText(database), bytes_before) << "reading does not migrate";
  EXPECT_FALSE(std::filesystem::exists(database + "-wal"));
}

// A resume of the old database, killed (in effect) after 36 of its 64 cases:
// migrated to schema 3, its 36 cases replayed as the old binary wrote them
// (bit for bit), and the rest evaluated by this code. (Not compared with the
// old binary's cases beyond 36: this code may round differently, and the
// search follows its values. That a resume continues exactly as the
// uninterrupted run of the same code is tests/faults/resume_kill_test.sh's.)
TEST(RecorderSchema2, ResumeMigratesAndReplaysExactly) {
  TempDir dir;
  const std::string run = LoadFixture(dir);
  const std::string database = run + "/cases.sqlite";
  const std::vector<OldCase> old = OldCases(database);
  {
    SqliteFile db(database);
    db.Exec(
        "DELETE FROM cases WHERE id > 36; UPDATE railopt_state SET value = 'running' WHERE"
        " key = 'status'; DELETE FROM railopt_state WHERE key = 'summary'");
  }
  RunOptions options;
  options.out_dir = run;
  options.resume = true;
  options.show_progress = false;
  const auto result = RunStudy(dir.path() + "/pareto.toml", options);
  EXPECT_EQ((*result.summary)["replayed_evaluations"], 36);
  {
    SqliteFile db(database);
    EXPECT_EQ(db.Text("SELECT value FROM railopt_meta WHERE key = 'schema_version'"), "3");
    EXPECT_EQ(db.Text("SELECT count(*) FROM cases WHERE typeof(point) = 'blob' AND"
                      " typeof(metrics) = 'blob' AND typeof(objectives) = 'blob'"),
              std::to_string(kFixtureCases));
    EXPECT_EQ(db.Text("SELECT count(*) FROM sqlite_master WHERE name = 'cases_point'"), "1");
    EXPECT_EQ(db.Text("PRAGMA freelist_count"), "0") << "the old table's pages given back";
  }
  const std::vector<RecordedCase> cases = CaseReader::Open(run)->Cases();
  ASSERT_EQ(cases.size(), old.size());
  for (size_t i = 0; i < 36; ++i) ExpectCaseEquals(old[i], cases[i]);
  for (size_t i = 36; i < cases.size(); ++i)
    EXPECT_EQ(cases[i].id, static_cast<std::int64_t>(i + 1));
  // And the new view answers as the old one did on the replayed cases.
  size_t low_damping = 0;
  for (size_t i = 0; i < 36; ++i) low_damping += !old[i].metrics.empty() && old[i].metrics[3] < 0.1;
  EXPECT_EQ(CaseReader::Open(run)->Cases("damping_ratio < 0.1 AND id <= 36").size(), low_damping);
}

// `null`, what schema 2 wrote for an absent metric, is NaN in the blob and
// NULL in the view: absent before the migration and after it.
TEST(RecorderSchema2, AnAbsentMetricStaysAbsentThroughTheMigration) {
  TempDir dir;
  const std::string run = LoadFixture(dir);
  {
    SqliteFile db(run + "/cases.sqlite");
    db.Exec("UPDATE cases SET metrics = '[1.5,null,0.25,0.125]' WHERE id = 1");
  }
  auto check = [&run](const char* when) {
    const auto reader = CaseReader::Open(run);
    const RecordedCase first = reader->CasesWithIds({1}).at(0);
    EXPECT_EQ(first.metrics.Get("rms_displacement_in"), 1.5) << when;
    EXPECT_TRUE(Metrics::IsAbsent(first.metrics.Get("rms_velocity_in_s"))) << when;
    const auto absent = reader->Cases("rms_velocity_in_s IS NULL AND status = 'ok'");
    ASSERT_EQ(absent.size(), 1u) << when;
    EXPECT_EQ(absent[0].id, 1) << when;
  };
  check("schema 2");
  CaseRecorder::OpenForResume(dir.path() + "/run");  // migrates, then closes
  check("schema 3");
}

// A stored list that is not what schema 2 wrote stops the migration: the
// database is left as it was (one transaction), and the error names it.
TEST(RecorderSchema2, AFailedMigrationLeavesTheDatabaseAsItWas) {
  TempDir dir;
  const std::string run = LoadFixture(dir);
  const std::string database = run + "/cases.sqlite";
  {
    SqliteFile db(database);
    db.Exec("UPDATE cases SET metrics = '[1.5, oops]' WHERE id = 40");
  }
  try {
    CaseRecorder::OpenForResume(run);
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("cases.sqlite"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("not a JSON array"), std::string::npos)
        << error.what();
  }
  SqliteFile db(database);
  EXPECT_EQ(db.Text("SELECT value FROM railopt_meta WHERE key = 'schema_version'"), "2");
  EXPECT_EQ(db.Text("SELECT count(*) FROM cases WHERE typeof(metrics) = 'text'"),
            std::to_string(kFixtureCases));
  EXPECT_EQ(db.Text("SELECT metrics FROM cases WHERE id = 40"), "[1.5, oops]");
  EXPECT_EQ(db.Text("SELECT count(*) FROM sqlite_master WHERE name = 'case_values'"), "1");
}

// A resume refused (the study file changed) does not migrate: the old
// railopt can still resume the database the new one refused.
TEST(RecorderSchema2, ARefusedResumeLeavesTheDatabaseAsItWas) {
  TempDir dir;
  const std::string run = LoadFixture(dir);
  const std::string bytes_before = ReadText(run + "/cases.sqlite");
  dir.Write("pareto.toml", ReadText(dir.path() + "/pareto.toml") + "# edited\n");
  RunOptions options;
  options.out_dir = run;
  options.resume = true;
  options.show_progress = false;
  try {
    RunStudy(dir.path() + "/pareto.toml", options);
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("changed"), std::string::npos) << error.what();
  }
  EXPECT_EQ(ReadText(run + "/cases.sqlite"), bytes_before);
}

// Schema 3: each list is 8 little-endian bytes a value, and every double
// reads back bit for bit (the shortest text already did; -0, subnormals,
// infinities and absent metrics too, which the text wrote as null).
TEST(RecorderBinary, ListsAreLittleEndianDoublesThatReadBackBitForBit) {
  TempDir dir;
  const double kInf = std::numeric_limits<double>::infinity();
  RecordedCase c;
  c.point = {0.1, -0.0, 5e-324};
  c.inputs = {{"a", 1.0 / 3.0}};
  c.metrics.Add("x_in", 0.1 + 0.2);
  c.metrics.AddAbsent("y_in");
  c.metrics.Add("z_in", -kInf);
  c.objectives = {1e308, -2.5};
  {
    const RecorderMetadata meta{.study_path = "/tmp/binary.toml",
                                .study_text = "binary",
                                .study_hash = ContentHash("binary"),
                                .code_version = "test",
                                .kind = "sweep",
                                .overrides = "",
                                .seed = 0,
                                .threads = 1};
    auto recorder = CaseRecorder::Create(dir.path(), meta, false);
    recorder->Record(c);
    recorder->Flush();
  }
  const auto back = CaseReader::Open(dir.path())->Cases().at(0);
  EXPECT_TRUE(SameDoubleBits(back.point, c.point));
  EXPECT_TRUE(SameDoubleBits(NamedValues(back.inputs), NamedValues(c.inputs)));
  EXPECT_TRUE(SameDoubleBits(back.metrics.values(), c.metrics.values()));
  EXPECT_TRUE(Metrics::IsAbsent(back.metrics.Get("y_in")));
  EXPECT_TRUE(SameDoubleBits(back.objectives, c.objectives));
  EXPECT_TRUE(back.constraints.empty() && back.equalities.empty());
  SqliteFile db(dir.path() + "/cases.sqlite");
  EXPECT_EQ(db.Text("SELECT value FROM railopt_meta WHERE key = 'schema_version'"), "3");
  // 0.1 is 0x3FB999999999999A: little-endian, its low byte first.
  EXPECT_EQ(db.Text("SELECT hex(substr(point, 1, 8)) FROM cases"), "9A9999999999B93F");
  EXPECT_EQ(db.Text("SELECT length(metrics) || ' ' || length(constraints) FROM cases"), "24 0");
  const auto reader = CaseReader::Open(dir.path());
  EXPECT_EQ(reader->Cases("y_in IS NULL AND x_in = 0.1 + 0.2 AND a > 0.333").size(), 1u);
  EXPECT_EQ(reader->Cases("z_in < -1e308").size(), 1u);
}

}  // namespace
}  // namespace railopt::runner
