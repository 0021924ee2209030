// The case recorder (OpenMDAO's idea, an SQLite database): every evaluation of
// every study, recorded as it completes, in `DIR/cases.sqlite`.
//
// - WAL mode, one writer: producers (any thread) push cases into a queue; one
//   writer thread commits them in transactions (a batch at a time, or every
//   `flush_interval_s`), so evaluation threads never wait on the disk and the
//   database can be read while a study runs.
// - Stored: the study file (text and SHA-256-like hash), the code version, the
//   overrides, the seed; per case the unit-box point, inputs, every metric, the
//   status and failure reason, wall time, thread. Names are stored once: a case
//   holds its inputs and metrics as blobs of little-endian doubles and the id
//   of their name lists (table `name_sets`); the view `case_values` has one
//   column per name (schema version 3, docs/recorder.md; a database of
//   version 2, numbers as JSON text, is read as it is and migrated when a
//   study is resumed).
// - A killed run (Ctrl-C, SIGTERM, SIGKILL, power cut) loses at most the cases
//   of the last uncommitted transaction; `railopt resume` replays the study and
//   takes every recorded point from the database instead of recomputing it.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/runner/record/folder_lock.h>

struct sqlite3;

namespace railopt::runner {

struct RecordedCase {
  std::int64_t id = 0;        // assigned by the database (evaluation order)
  std::vector<double> point;  // the algorithm's coordinates (unit box)
  std::vector<std::pair<std::string, double>> inputs;  // design variables in their units
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;
  Metrics metrics;
  double objective = 0.0;           // single-objective studies
  std::vector<double> objectives;   // multi-objective studies
  std::vector<double> constraints;  // g <= 0 feasible
  std::vector<double> equalities;
  double wall_time_s = 0.0;
  int thread = 0;
};

struct RecorderMetadata {
  std::string study_path;    // absolute path of the study file
  std::string study_text;    // its content when the run started
  std::string study_hash;    // hex digest of study_text
  std::string code_version;  // railopt version and git revision
  std::string kind;          // optimize, sweep, pareto, ...
  std::string overrides;     // --set arguments, one per line
  std::uint64_t seed = 0;
  int threads = 0;
};

// Opens or creates DIR/cases.sqlite. Throws UserError with the path for a file
// that is not a railopt case database (corrupt, foreign, newer schema).
class CaseRecorder {
 public:
  struct Options {
    // Seconds between commits when cases trickle in one by one.
    double flush_interval_s = 0.5;
  };

  // A new study in DIR. Refuses (UserError) when DIR already holds a case
  // database, unless `overwrite` (then the old database is removed first).
  static std::unique_ptr<CaseRecorder> Create(const std::string& directory,
                                              const RecorderMetadata& metadata, bool overwrite,
                                              Options options);
  static std::unique_ptr<CaseRecorder> Create(const std::string& directory,
                                              const RecorderMetadata& metadata, bool overwrite) {
    return Create(directory, metadata, overwrite, Options{});
  }
  // An interrupted study in DIR, to continue.
  static std::unique_ptr<CaseRecorder> OpenForResume(const std::string& directory);

  ~CaseRecorder();  // flushes and closes
  CaseRecorder(const CaseRecorder&) = delete;
  CaseRecorder& operator=(const CaseRecorder&) = delete;

  // Thread-safe; returns at once (the writer thread commits). The case is
  // rendered to its column texts on the calling thread (the evaluation threads
  // run in parallel; the one writer thread then only binds and commits).
  // `metrics`, when given, is recorded instead of record.metrics (no copy).
  void Record(const RecordedCase& record, const Metrics* metrics = nullptr);
  void RecordBatch(const std::vector<RecordedCase>& records);
  // Blocks until everything recorded so far is committed. Throws UserError if
  // the writer failed (a full disk, say): cases from then on were not recorded.
  void Flush();
  // Study-level state (status "running"/"complete", summary JSON, ...).
  void SetState(const std::string& key, const std::string& value);
  // A state entry (a resumed study's, before this run sets it). Flushes first.
  std::optional<std::string> State(const std::string& key);

  const RecorderMetadata& metadata() const { return metadata_; }
  // Cases already in the database (for resume), in evaluation order, one at
  // a time: a resume keeps of each only what its replay needs.
  void ForEachRecordedCase(const std::function<void(RecordedCase&&)>& visit) const;
  std::int64_t committed() const { return committed_.load(); }

  // What recording has cost so far (SUNDIALS-style integrator statistics).
  struct Statistics {
    std::int64_t cases = 0;         // recorded by the study (Record calls)
    std::int64_t duplicates = 0;    // points already in the table, not stored again
    std::int64_t transactions = 0;  // committed batches
    std::int64_t checkpoints = 0;   // WAL checkpoints run by the writer
    double writer_cpu_s = 0.0;      // CPU time of the writer thread, s
    double render_s = 0.0;          // time evaluation threads spent rendering and queueing, s
  };
  Statistics statistics() const;

 private:
  CaseRecorder(std::string path, sqlite3* db, RecorderMetadata metadata, Options options,
               std::unique_ptr<FolderLock> lock);
  // Pending cases, as one contiguous byte buffer: each case's eight rendered
  // columns (six blobs of doubles, the status and reason texts) are appended
  // to `text` (offsets in `spans`) with its scalar numbers in
  // `rows`. The producers render into a thread-local scratch and append under
  // the lock; the writer swaps the whole queue out. In steady state no case
  // allocates: per-case strings interleaved with the models' own allocations
  // in the evaluation threads' heaps made their malloc ~3x slower and the
  // study ~10-20 % slower (measured with perf on the 20 000-case study; see
  // docs/recorder.md).
  struct Row {
    double objective = 0.0, wall_time_s = 0.0;
    int thread = 0;
    int input_names = 0, metric_names = 0;  // name_sets ids
  };
  // point, inputs, status, reason, metrics, objectives, constraints, equalities
  static constexpr int kRenderedColumns = 8;
  struct Queue {
    std::string text;
    std::vector<std::array<std::size_t, kRenderedColumns + 1>> spans;  // column starts, end
    std::vector<Row> rows;
    size_t size() const { return rows.size(); }
    bool empty() const { return rows.empty(); }
    void clear() {
      text.clear();
      spans.clear();
      rows.clear();
    }
  };
  // The id of the list of `count` names name_at(0..count-1) (registered on
  // first sight). Threads keep a copy of the lists they have met, so the lock
  // is taken only for a list new to the thread.
  template <typename NameAt>
  int NameSetId(size_t count, NameAt name_at);
  void Append(const RecordedCase& record, const Metrics& metrics);
  void WriterLoop();
  // One transaction: the name lists from `first_new_name_set` on and the view
  // over all of `name_sets` (empty: no new list), then the cases.
  void WriteBatch(const Queue& batch, const std::vector<std::vector<std::string>>& name_sets,
                  size_t first_new_name_set);

  std::unique_ptr<FolderLock> lock_;  // first: held until the database is closed
  std::string path_;
  sqlite3* db_;
  RecorderMetadata metadata_;
  Options options_;
  const std::uint64_t serial_;  // tells recorders apart in the per-thread name caches
  mutable std::mutex mutex_;
  std::vector<std::vector<std::string>> name_sets_;  // id - 1 -> names; guarded by mutex_
  size_t name_sets_in_database_ = 0;                 // guarded by mutex_
  // The writer's: hash of a recorded point's bytes -> its case id. Points are
  // unique in the table; an index on them would take random-order inserts,
  // which at 64 KiB pages dirtied ~20 index pages per transaction (more than
  // half of what a 20 000-case study wrote to the WAL).
  std::unordered_multimap<std::uint64_t, std::int64_t> recorded_points_;
  std::condition_variable wake_;
  std::condition_variable flushed_;
  Queue queue_;
  Queue batch_;  // the writer's: swapped with queue_, capacity kept
  std::int64_t pushed_ = 0;
  bool flush_requested_ = false;
  static constexpr size_t kBatchSize = 1024;  // evaluations per transaction at most
  // Cases queued at most: past it a producer waits for the writer's next
  // commit. The writer runs at the lowest priority, and with every core
  // evaluating at thousands of cases a second it would otherwise fall ever
  // further behind (a million-case study held 550 000 cases uncommitted at 90 %
  // of its run): the bound keeps what a kill loses, and the memory, to a few
  // batches.
  static constexpr size_t kMaxQueued = 8 * kBatchSize;
  std::atomic<std::int64_t> committed_{0};
  Statistics statistics_;  // guarded by mutex_
  bool stop_ = false;
  std::string writer_error_;  // why the writer stopped, if it did; guarded by mutex_
  std::thread writer_;
};

// What became of one case, without its inputs and metrics: a few numbers a
// case, read fast over a whole study (the dashboard's progress).
struct CaseOutcome {
  std::int64_t id = 0;
  EvaluationStatus status = EvaluationStatus::kOk;
  double objective = 0.0;
  std::vector<double> objectives, constraints, equalities;
  double recorded_at = 0.0;  // Julian day (UTC) of the commit; 0: not recorded
};

// One page of the cases a condition matches, in the order of one column.
struct CaseQuery {
  std::string where;            // as CaseReader::Cases; empty: every case
  std::string order_by = "id";  // a name of CaseReader::ColumnNames()
  bool descending = false;
  std::int64_t offset = 0;
  std::int64_t limit = 50;
};
struct CasePage {
  std::int64_t matching = 0;  // cases the condition matches, on every page
  std::vector<RecordedCase> cases;
};

// Read-only access to a study folder's database (safe while a study runs).
class CaseReader {
 public:
  static std::unique_ptr<CaseReader> Open(const std::string& directory);
  ~CaseReader();
  CaseReader(const CaseReader&) = delete;
  CaseReader& operator=(const CaseReader&) = delete;

  RecorderMetadata metadata() const;
  std::optional<std::string> State(const std::string& key) const;
  // All cases in evaluation order; `where` is an SQL condition over the columns
  // id, status, reason, wall_time_s, thread and one column per input and metric
  // (by its name, e.g. `rms_front_accel_g < 0.05 AND status = 'ok'`); names
  // that are not SQL identifiers (max(NAME), NAME@SCENARIO) as written.
  std::vector<RecordedCase> Cases(const std::string& where = "") const;
  // The same cases one at a time, without holding them: a listing of a
  // million cases in constant memory. UserError for a bad condition (before
  // the first visit when SQLite can tell; else where it evaluates it).
  void ForEachCase(const std::string& where,
                   const std::function<void(RecordedCase&&)>& visit) const;
  std::int64_t Count() const;

  // Opened without writing anything into the folder (recorder_sqlite.h,
  // OpenDatabaseToRead): no -wal or -shm file is created beside a database
  // that no study writes.
  static std::unique_ptr<CaseReader> OpenToRead(const std::string& directory);
  // The id of the last case: the number of cases (ids are 1, 2, ...: a case
  // is never deleted), without counting them.
  std::int64_t LastId() const;
  // The columns a condition or an order may name: id, status, reason,
  // objective, wall_time_s, thread, then every input and metric name.
  std::vector<std::string> ColumnNames() const;
  // The cases `query.where` matches (the condition checked as Cases checks
  // it), ordered by `query.order_by` (then id), from `offset`, at most `limit`.
  // UserError for a bad condition or an unknown column.
  CasePage Page(const CaseQuery& query) const;
  // The cases of these ids, in id order (an id not recorded is left out).
  std::vector<RecordedCase> CasesWithIds(const std::vector<std::int64_t>& ids) const;
  // What became of the cases after `after_id`, in id order, at most `limit`.
  std::vector<CaseOutcome> Outcomes(std::int64_t after_id, std::int64_t limit) const;

 private:
  // Opens DIR/cases.sqlite with `open` and checks its schema.
  static std::unique_ptr<CaseReader> OpenWith(const std::string& directory,
                                              sqlite3* (*open)(const std::string&));
  explicit CaseReader(sqlite3* db, std::string path);
  sqlite3* db_;
  std::string path_;
};

// `where` with every name of `names` that SQL would not read as one column
// (max(rms_front_accel_g), rms_front_accel_g@worn-120) double-quoted, outside
// the condition's string literals and quoted identifiers.
std::string QuoteColumnNames(const std::string& where, const std::vector<std::string>& names);

// Hex digest used for the study-file hash (FNV-1a 64-bit twice; a change
// detector, not a cryptographic hash).
std::string ContentHash(const std::string& text);
// The status a recorded status text names (ToString(EvaluationStatus)); an
// unknown text reads as an infeasible design.
EvaluationStatus StatusFromString(const std::string& text);

// A study's status, its database's state "status": running while it runs (or
// after it was killed), then how it ended. Recorded as "running", "complete",
// "interrupted" (a signal stopped it) and "budget-spent" (its wall-time budget).
enum class StudyStatus { kRunning, kComplete, kInterrupted, kBudgetSpent };
const char* ToString(StudyStatus status);
// The status a recorded text names; none for a text railopt does not write.
std::optional<StudyStatus> ParseStudyStatus(std::string_view text);
// The termination a stopped study's summary reports (kInterrupted:
// "interrupted", kBudgetSpent: "wall-time-budget"); a bug for another status.
const char* StopTermination(StudyStatus status);
std::string DatabasePath(const std::string& directory);

}  // namespace railopt::runner
