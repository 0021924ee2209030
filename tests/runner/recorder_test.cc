#include <railopt/runner/record/recorder.h>

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "test_files.h"
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {
namespace {

using railopt::testing::kOscillatorStudy;
using railopt::testing::TempDir;
using railopt::testing::WriteOscillatorStudy;

RecorderMetadata Meta() { return railopt::testing::TestRecorderMetadata(); }

RecordedCase Case(double x, double metric) {
  RecordedCase c;
  c.point = {x, 1.0 - x};
  c.inputs = {{"a.b", x * 10.0}};
  c.metrics.Add("rms_x_in", metric);
  c.objective = metric;
  c.constraints = {metric - 1.0};
  return c;
}

TEST(Recorder, RecordsAndReadsBackEveryFieldInOrder) {
  TempDir dir;
  {
    auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
    for (int i = 0; i < 100; ++i) recorder->Record(Case(i / 100.0, i * 0.5));
    recorder->Flush();
    EXPECT_EQ(recorder->committed(), 100);
  }
  const auto reader = CaseReader::Open(dir.path());
  EXPECT_EQ(reader->Count(), 100);
  EXPECT_EQ(reader->metadata().seed, 7u);
  EXPECT_EQ(reader->metadata().study_hash, ContentHash("text"));
  const auto cases = reader->Cases();
  ASSERT_EQ(cases.size(), 100u);
  EXPECT_EQ(cases[42].point[0], 0.42) << "points round-trip exactly (they are replay keys)";
  EXPECT_EQ(cases[42].metrics.Get("rms_x_in"), 21.0);
  EXPECT_EQ(cases[42].inputs[0].first, "a.b");
  const auto filtered = reader->Cases("rms_x_in > 40 AND \"a.b\" < 9.5");
  EXPECT_EQ(filtered.size(), 14u);  // i = 81..94
}

TEST(Recorder, AWhereConditionStaysACondition) {
  TempDir dir;
  {
    auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
    for (int i = 0; i < 10; ++i) recorder->Record(Case(i / 10.0, i * 0.5));
  }
  const auto reader = CaseReader::Open(dir.path());
  EXPECT_EQ(reader->Cases("rms_x_in > 3 -- the large ones").size(), 3u);
  // Closing the query's parenthesis read rows that are not cases (and failed
  // on their JSON); a second statement was ignored.
  EXPECT_THROW(reader->Cases("0) UNION SELECT 1,'x',1,'[1]','ok','',1,'[1]',0,'','','',0,0 --"),
               UserError);
  EXPECT_THROW(reader->Cases("1); SELECT 1"), UserError);
  EXPECT_THROW(reader->Cases(std::string("1\0 garbage", 10)), UserError);
  // An error while the condition is evaluated is an error, not "no cases".
  try {
    reader->Cases("abs(-9223372036854775807 - 1) > 0");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.key(), "where");
    EXPECT_NE(std::string(e.what()).find("overflow"), std::string::npos) << e.what();
  }
}

TEST(Recorder, ASecondRunIntoTheSameFolderRefusesUnlessOverwrite) {
  TempDir dir;
  { CaseRecorder::Create(dir.path(), Meta(), false)->Record(Case(0.1, 1.0)); }
  EXPECT_THROW(CaseRecorder::Create(dir.path(), Meta(), false), UserError);
  { CaseRecorder::Create(dir.path(), Meta(), true); }
  EXPECT_EQ(CaseReader::Open(dir.path())->Count(), 0);
}

TEST(Recorder, DuplicatePointsAreStoredOnce) {
  TempDir dir;
  {
    auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
    recorder->Record(Case(0.5, 1.0));
    recorder->Record(Case(0.5, 1.0));
  }
  EXPECT_EQ(CaseReader::Open(dir.path())->Count(), 1);
}

// One writer per folder: while a recorder holds it, neither a resume nor an
// overwrite can open it (the message names this process); once it is closed,
// a resume can.
TEST(Recorder, ASecondWriterOfAFolderIsRefusedWhileTheFirstHoldsIt) {
  TempDir dir;
  auto first = CaseRecorder::Create(dir.path(), Meta(), false);
  first->Record(Case(0.1, 1.0));
  first->Flush();
  try {
    CaseRecorder::OpenForResume(dir.path());
    FAIL() << "a second writer was let in";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(::getpid())), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(CaseRecorder::Create(dir.path(), Meta(), true), UserError);
  EXPECT_EQ(CaseReader::Open(dir.path())->Count(), 1);  // readers are not locked out
  first.reset();
  EXPECT_NO_THROW(CaseRecorder::OpenForResume(dir.path()));
}

// The database itself refuses a second row for a recorded point, whatever
// writes it (the unique index cases_point).
TEST(Recorder, TheDatabaseRefusesADuplicatePoint) {
  TempDir dir;
  { CaseRecorder::Create(dir.path(), Meta(), false)->Record(Case(0.5, 1.0)); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir.path() + "/cases.sqlite").c_str(), &db), SQLITE_OK);
  const int code = sqlite3_exec(db, "INSERT INTO cases(point) SELECT point FROM cases LIMIT 1",
                                nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_EQ(code, SQLITE_CONSTRAINT);
  EXPECT_EQ(CaseReader::Open(dir.path())->Count(), 1);
}

// Cases whose name lists differ (a failed case has no metrics; another model
// reports other metrics) are stored with their own lists and read back with
// their own names; the view and --where see every name.
TEST(Recorder, CasesWithDifferentNameListsReadBackWithTheirOwnNames) {
  TempDir dir;
  {
    auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
    recorder->Record(Case(0.1, 1.0));
    RecordedCase failed = Case(0.2, 0.0);
    failed.metrics = Metrics();
    failed.status = EvaluationStatus::kUnstable;
    failed.reason = "closed loop unstable";
    recorder->Record(failed);
    RecordedCase other = Case(0.3, 2.0);
    other.metrics.Add("avg_flow_lbm_s", 0.25);
    recorder->Record(other);
    recorder->Record(Case(0.4, 3.0));
  }
  const auto reader = CaseReader::Open(dir.path());
  const auto cases = reader->Cases();
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].metrics.items().size(), 1u);
  EXPECT_EQ(cases[1].metrics.items().size(), 0u);
  EXPECT_EQ(cases[1].status, EvaluationStatus::kUnstable);
  EXPECT_EQ(cases[1].reason, "closed loop unstable");
  ASSERT_EQ(cases[2].metrics.items().size(), 2u);
  EXPECT_EQ(cases[2].metrics.Get("avg_flow_lbm_s"), 0.25);
  EXPECT_EQ(cases[3].metrics.Get("rms_x_in"), 3.0);
  EXPECT_EQ(reader->Cases("avg_flow_lbm_s > 0").size(), 1u);
  EXPECT_EQ(reader->Cases("rms_x_in >= 2").size(), 2u);
  EXPECT_EQ(reader->Cases("status = 'unstable'").size(), 1u);
  // The view is plain SQL and one function, railopt_value(blob, i), for
  // sqlite3 and other tools: another program registers it as docs/recorder.md
  // shows (here written from that description, not railopt's own).
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(DatabasePath(dir.path()).c_str(), &db, SQLITE_OPEN_READONLY, nullptr),
            SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  const char* query = "SELECT \"a.b\", rms_x_in FROM case_values WHERE id = 4";
  ASSERT_NE(sqlite3_prepare_v2(db, query, -1, &stmt, nullptr), SQLITE_OK);
  EXPECT_STREQ(sqlite3_errmsg(db), "no such function: railopt_value");
  sqlite3_create_function(
      db, "railopt_value", 2, SQLITE_UTF8, nullptr,
      [](sqlite3_context* context, int, sqlite3_value** argument) {
        const auto* bytes = static_cast<const unsigned char*>(sqlite3_value_blob(argument[0]));
        const int index = sqlite3_value_int(argument[1]);
        if (bytes == nullptr || 8 * index + 8 > sqlite3_value_bytes(argument[0]))
          return sqlite3_result_null(context);
        std::uint64_t bits = 0;  // little-endian, whatever the host's order
        for (int b = 7; b >= 0; --b) bits = bits << 8 | bytes[8 * index + b];
        sqlite3_result_double(context, std::bit_cast<double>(bits));
      },
      nullptr, nullptr);
  ASSERT_EQ(sqlite3_prepare_v2(db, query, -1, &stmt, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_DOUBLE_EQ(sqlite3_column_double(stmt, 0), 4.0);
  EXPECT_DOUBLE_EQ(sqlite3_column_double(stmt, 1), 3.0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
}

TEST(Recorder, ResumedRecorderKeepsItsNameListsAndDuplicates) {
  TempDir dir;
  { CaseRecorder::Create(dir.path(), Meta(), false)->Record(Case(0.1, 1.0)); }
  {
    auto recorder = CaseRecorder::OpenForResume(dir.path());
    recorder->Record(Case(0.1, 1.0));  // recorded before the interruption
    RecordedCase other = Case(0.2, 2.0);
    other.metrics.Add("avg_power_kw", 5.0);
    recorder->Record(other);
    recorder->Flush();
    EXPECT_EQ(recorder->statistics().cases, 2);
    EXPECT_EQ(recorder->statistics().duplicates, 1);
  }
  const auto cases = CaseReader::Open(dir.path())->Cases();
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].metrics.Get("rms_x_in"), 1.0);
  EXPECT_EQ(cases[1].metrics.Get("avg_power_kw"), 5.0);
}

// A writer that cannot write (here: the table is gone) stops recording and
// Flush() says why; nothing crashes and the study's thread carries on.
TEST(Recorder, AWriterFailureIsReportedByFlushNotACrash) {
  TempDir dir;
  auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
  recorder->Record(Case(0.1, 1.0));
  recorder->Flush();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(DatabasePath(dir.path()).c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DROP VIEW case_values; DROP TABLE cases;", nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
  recorder->Record(Case(0.2, 2.0));
  try {
    recorder->Flush();
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("case recorder stopped"), std::string::npos)
        << error.what();
    EXPECT_NE(std::string(error.what()).find("cases.sqlite"), std::string::npos) << error.what();
  }
  recorder->Record(Case(0.3, 3.0));  // dropped, not queued without bound
  EXPECT_THROW(recorder->Flush(), UserError);
}

TEST(Recorder, CorruptOrForeignFileIsAClearErrorNotACrash) {
  TempDir dir;
  dir.Write("cases.sqlite", "this is not a database at all, just some text that is long enough");
  try {
    CaseReader::Open(dir.path());
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("cases.sqlite"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("not a case database"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(CaseRecorder::OpenForResume(dir.path()), UserError);
  // A real SQLite file of another program.
  TempDir foreign;
  { auto recorder = CaseRecorder::Create(foreign.path(), Meta(), false); }
  std::filesystem::remove(foreign.path() + "/cases.sqlite");
  std::system(
      ("sqlite3 " + foreign.path() + "/cases.sqlite 'CREATE TABLE t(x);' 2>/dev/null").c_str());
  if (std::filesystem::exists(foreign.path() + "/cases.sqlite")) {
    try {
      CaseReader::Open(foreign.path());
      FAIL() << "expected UserError";
    } catch (const UserError& error) {
      EXPECT_NE(std::string(error.what()).find("not a railopt case database"), std::string::npos)
          << error.what();
    }
  }
}

TEST(Recorder, ReadableWhileAStudyWrites) {
  TempDir dir;
  auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
  for (int i = 0; i < 10; ++i) recorder->Record(Case(i / 100.0, i));
  recorder->Flush();
  const auto reader = CaseReader::Open(dir.path());  // writer still open (WAL)
  EXPECT_EQ(reader->Count(), 10);
  for (int i = 10; i < 20; ++i) recorder->Record(Case(i / 100.0, i));
  recorder->Flush();
  EXPECT_EQ(reader->Count(), 20);
}

// Evaluation threads record concurrently while a reader polls the database:
// every case arrives once (the ThreadSanitizer build runs this too).
TEST(Recorder, ManyThreadsRecordWhileAReaderReads) {
  TempDir dir;
  auto recorder = CaseRecorder::Create(dir.path(), Meta(), false);
  constexpr int kThreads = 4, kEach = 300;
  std::atomic<bool> done{false};
  std::int64_t last_seen = 0;
  std::thread reader_thread([&] {
    const auto reader = CaseReader::Open(dir.path());
    while (!done.load()) last_seen = std::max(last_seen, reader->Count());
  });
  std::vector<std::thread> writers;
  for (int t = 0; t < kThreads; ++t) {
    writers.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) recorder->Record(Case(t + i / 1000.0, i));
    });
  }
  for (auto& w : writers) w.join();
  recorder->Flush();
  done = true;
  reader_thread.join();
  EXPECT_LE(last_seen, kThreads * kEach);
  EXPECT_EQ(CaseReader::Open(dir.path())->Count(), kThreads * kEach);
  EXPECT_EQ(recorder->statistics().duplicates, 0);
}

const std::string kSweepStudy = railopt::testing::OscillatorGridSweep(40, 40);

// A study run recording into `out_dir`, without progress lines.
RunOptions QuietInto(const std::string& out_dir) {
  RunOptions options;
  options.out_dir = out_dir;
  options.show_progress = false;
  return options;
}

TEST(Resume, ReplaysRecordedEvaluationsAndGivesTheSameResult) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "sweep.toml", kSweepStudy);
  RunOptions options = QuietInto(dir.path() + "/run");
  const auto first = RunStudy(path, options);
  EXPECT_EQ(CaseReader::Open(options.out_dir)->Count(), 1600);
  // A second run into the folder refuses; resume replays everything.
  EXPECT_THROW(RunStudy(path, options), UserError);
  options.resume = true;
  const auto again = RunStudy(path, options);
  EXPECT_EQ((*again.summary)["replayed_evaluations"], 1600);
  ASSERT_EQ(first.cases.size(), again.cases.size());
  for (size_t i = 0; i < first.cases.size(); ++i) {
    EXPECT_EQ(first.cases[i].evaluation.ok(), again.cases[i].evaluation.ok());
    if (first.cases[i].evaluation.ok()) {
      EXPECT_EQ(first.cases[i].evaluation.metrics.Get("rms_displacement_in"),
                again.cases[i].evaluation.metrics.Get("rms_displacement_in"));
    }
  }
  EXPECT_EQ(CaseReader::Open(options.out_dir)->Count(), 1600) << "nothing duplicated";
}

TEST(Resume, RefusesAChangedStudyFile) {
  TempDir dir;
  const auto path = WriteOscillatorStudy(dir, "sweep.toml", kSweepStudy);
  RunOptions options = QuietInto(dir.path() + "/run");
  RunStudy(path, options);
  dir.Write("sweep.toml", std::string(kSweepStudy) + "\n# edited\n");
  options.resume = true;
  try {
    RunStudy(path, options);
    FAIL() << "expected UserError";
  } catch (const UserError& error) {
    EXPECT_NE(std::string(error.what()).find("changed"), std::string::npos) << error.what();
  }
}

// The recorded study status and a stopped study's summary termination: two
// contracts for one status (docs/recorder.md); the recorded words read back.
TEST(StudyStatusTest, RecordedWordsAndStopTerminations) {
  std::string names;
  for (const StudyStatus status : {StudyStatus::kRunning, StudyStatus::kComplete,
                                   StudyStatus::kInterrupted, StudyStatus::kBudgetSpent}) {
    names += std::string(names.empty() ? "" : " ") + ToString(status);
    EXPECT_EQ(ParseStudyStatus(ToString(status)), status);
  }
  EXPECT_EQ(names, "running complete interrupted budget-spent");
  EXPECT_EQ(ParseStudyStatus("wall-time-budget"), std::nullopt);
  EXPECT_EQ(ParseStudyStatus(""), std::nullopt);
  EXPECT_STREQ(StopTermination(StudyStatus::kInterrupted), "interrupted");
  EXPECT_STREQ(StopTermination(StudyStatus::kBudgetSpent), "wall-time-budget");
}

TEST(StudyStatusDeathTest, AStudyThatDidNotStopHasNoStopTermination) {
  EXPECT_DEATH(StopTermination(StudyStatus::kComplete), "was not stopped");
}

}  // namespace
}  // namespace railopt::runner
