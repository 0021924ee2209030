#include <railopt/runner/record/recorder.h>

#include <sqlite3.h>
#ifdef __linux__
#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "case_blob.h"
#include "recorder_sqlite.h"
#include <railopt/core/error.h>

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;
using namespace recorder_detail;

// A name as a JSON string (the name lists are JSON arrays of names).
void AppendString(std::string* out, const std::string& text) {
  *out += '"';
  for (char c : text) {
    if (c == '"' || c == '\\') *out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;  // names never hold control characters
    *out += c;
  }
  *out += '"';
}

// The values as one blob into *out (case_blob.h), reusing its capacity (the
// recorder recycles its row buffers: no allocation per case in steady state).
void AssignDoubles(std::string* out, const std::vector<double>& values) {
  out->clear();
  AppendDoubles(out, values.data(), values.size());
}

// The values of named values (their names are stored once, in name_sets: a
// metric name is ~25 bytes against 8 for its value).
void AssignValues(std::string* out, const std::vector<std::pair<std::string, double>>& pairs) {
  out->clear();
  for (const auto& pair : pairs) AppendDoubles(out, &pair.second, 1);
}

std::string NamesJson(const std::vector<std::string>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) {
    if (i) out += ',';
    AppendString(&out, names[i]);
  }
  return out + "]";
}

std::atomic<std::uint64_t> g_next_recorder_serial{1};

// FNV-1a, 64-bit (the standard offset basis unless another is given).
std::uint64_t Fnv1a(const char* text, size_t size, std::uint64_t basis = 14695981039346656037ULL) {
  std::uint64_t h = basis;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(text[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

// No point is recorded twice, whatever writes the database: the writer checks
// its own map first, and the index refuses what escapes it (INSERT OR IGNORE).
constexpr const char* kUniquePointIndexSql =
    "CREATE UNIQUE INDEX IF NOT EXISTS cases_point ON cases(point);";

std::string DatabasePath(const std::string& directory) {
  return (fs::path(directory) / "cases.sqlite").string();
}

std::string ContentHash(const std::string& text) {
  char out[40];
  std::snprintf(
      out, sizeof out, "%016llx%016llx",
      static_cast<unsigned long long>(Fnv1a(text.data(), text.size())),
      static_cast<unsigned long long>(Fnv1a(text.data(), text.size(), 0x84222325cbf29ce4ULL)));
  return out;
}

std::unique_ptr<CaseRecorder> CaseRecorder::Create(const std::string& directory,
                                                   const RecorderMetadata& metadata, bool overwrite,
                                                   Options options) {
  const std::string path = DatabasePath(directory);
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) Fail(directory, "cannot create the study folder: " + error.message());
  auto lock = std::make_unique<FolderLock>(directory);  // before --overwrite removes anything
  if (fs::exists(path)) {
    if (!overwrite) {
      Fail(directory, "this folder already holds a study's case database; use `railopt resume " +
                          directory + "` to continue it, or --overwrite to start again");
    }
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix, error);
  }
  sqlite3* db = OpenDatabase(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  try {
    // 64 KiB pages (set before the first table): a case row is ~650 bytes and
    // a study writes tens of MB; the default 4 KiB pages multiply the page
    // writes (WAL and checkpoint) by 16.
    Exec(db, path, "PRAGMA page_size=65536");
    Exec(db, path, "PRAGMA journal_mode=WAL");
    Exec(db, path, "PRAGMA synchronous=NORMAL");
    // The schema and the study in one transaction: a database either holds
    // both or (its creation failed) is removed below.
    Exec(db, path, "BEGIN IMMEDIATE");
    Exec(db, path,
         "CREATE TABLE railopt_meta(key TEXT PRIMARY KEY, value TEXT);"
         "CREATE TABLE railopt_state(key TEXT PRIMARY KEY, value TEXT);"
         "CREATE TABLE name_sets(id INTEGER PRIMARY KEY, names TEXT NOT NULL);" +
             CasesTableSql("cases") + kUniquePointIndexSql + CaseValuesViewSql({}));
    Statement insert(db, path, "INSERT INTO railopt_meta(key, value) VALUES (?, ?)");
    const std::vector<std::pair<std::string, std::string>> rows = {
        {"schema_version", std::to_string(kSchemaVersion)},
        {"study_path", metadata.study_path},
        {"study_text", metadata.study_text},
        {"study_hash", metadata.study_hash},
        {"code_version", metadata.code_version},
        {"kind", metadata.kind},
        {"overrides", metadata.overrides},
        {"seed", std::to_string(metadata.seed)},
        {"threads", std::to_string(metadata.threads)}};
    for (const auto& [key, value] : rows) {
      insert.Text(1, key);
      insert.Text(2, value);
      insert.Run();
      sqlite3_reset(insert.stmt);
    }
    Exec(db, path, "COMMIT");
  } catch (...) {
    sqlite3_close(db);
    // Nothing was recorded in it yet: a half-made database would only make
    // `resume` fail later, so it goes now.
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix, error);
    throw;
  }
  return std::unique_ptr<CaseRecorder>(
      new CaseRecorder(path, db, metadata, options, std::move(lock)));
}

std::unique_ptr<CaseRecorder> CaseRecorder::OpenForResume(const std::string& directory) {
  const std::string path = DatabasePath(directory);
  if (!fs::exists(path)) Fail(directory, "no case database (cases.sqlite) in this folder");
  auto folder_lock = std::make_unique<FolderLock>(directory);
  sqlite3* db = OpenDatabase(path, SQLITE_OPEN_READWRITE);
  try {
    const int version = CheckSchema(db, path);
    Exec(db, path, "PRAGMA journal_mode=WAL");
    // A database of schema 2 (numbers as text) becomes schema 3 before a case
    // is added to it: one format in a table the writer appends to.
    if (version < kSchemaVersion) MigrateToBinary(db, path, LoadNameSets(db, path));
    // A database of an earlier version gets the index now; one that already
    // holds duplicate rows (written before it) cannot, and keeps the writer's
    // own check.
    sqlite3_exec(db, kUniquePointIndexSql, nullptr, nullptr, nullptr);
    const NameSets sets = LoadNameSets(db, path);
    std::unique_ptr<CaseRecorder> recorder(
        new CaseRecorder(path, db, ReadMetadata(db, path), Options{}, std::move(folder_lock)));
    std::lock_guard<std::mutex> lock(recorder->mutex_);
    recorder->name_sets_ = sets;
    recorder->name_sets_in_database_ = sets.size();
    return recorder;
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

CaseRecorder::CaseRecorder(std::string path, sqlite3* db, RecorderMetadata metadata,
                           Options options, std::unique_ptr<FolderLock> lock)
    : lock_(std::move(lock)),
      path_(std::move(path)),
      db_(db),
      metadata_(std::move(metadata)),
      options_(options),
      serial_(g_next_recorder_serial++) {
  writer_ = std::thread([this] { WriterLoop(); });
}

CaseRecorder::~CaseRecorder() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  writer_.join();
  sqlite3_close(db_);
}

template <typename NameAt>
int CaseRecorder::NameSetId(size_t count, NameAt name_at) {
  struct Known {
    std::uint64_t recorder;
    int id;
    std::vector<std::string> names;
  };
  thread_local std::vector<Known> known;  // this thread's copy of the lists it has met
  auto same = [count, &name_at](const std::vector<std::string>& names) {
    if (names.size() != count) return false;
    for (size_t i = 0; i < count; ++i) {
      if (names[i] != name_at(i)) return false;
    }
    return true;
  };
  for (const auto& k : known) {
    if (k.recorder == serial_ && same(k.names)) return k.id;
  }
  std::erase_if(known, [this](const Known& k) { return k.recorder != serial_; });
  std::vector<std::string> names;
  names.reserve(count);
  for (size_t i = 0; i < count; ++i) names.push_back(name_at(i));
  int id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 0; i < name_sets_.size() && id == 0; ++i) {
      if (same(name_sets_[i])) id = static_cast<int>(i) + 1;
    }
    if (id == 0) {
      name_sets_.push_back(names);
      id = static_cast<int>(name_sets_.size());
    }
  }
  known.push_back({serial_, id, std::move(names)});
  return id;
}

void CaseRecorder::Append(const RecordedCase& c, const Metrics& metrics) {
  const auto start = std::chrono::steady_clock::now();
  // The name lists first: a case is queued only after its lists are
  // registered, so every list a queued case names is in name_sets_.
  const int input_names = NameSetId(
      c.inputs.size(), [&c](size_t i) -> const std::string& { return c.inputs[i].first; });
  const int metric_names = NameSetId(
      metrics.size(), [&metrics](size_t i) -> const std::string& { return metrics.name(i); });
  // The columns rendered into this thread's scratch (capacity kept), then
  // copied into the shared buffer under the lock.
  thread_local std::array<std::string, kRenderedColumns> scratch;
  AssignDoubles(&scratch[0], c.point);
  AssignValues(&scratch[1], c.inputs);
  scratch[2] = ToString(c.status);
  scratch[3] = c.reason;
  AssignDoubles(&scratch[4], metrics.values());
  AssignDoubles(&scratch[5], c.objectives);
  AssignDoubles(&scratch[6], c.constraints);
  AssignDoubles(&scratch[7], c.equalities);
  bool wake = false;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (queue_.size() >= kMaxQueued) {
      wake_.notify_one();
      flushed_.wait(lock, [this] { return queue_.size() < kMaxQueued || !writer_error_.empty(); });
    }
    if (!writer_error_.empty()) return;  // nothing more can be committed (Flush reports why)
    std::array<std::size_t, kRenderedColumns + 1> span;
    for (int k = 0; k < kRenderedColumns; ++k) {
      span[static_cast<size_t>(k)] = queue_.text.size();
      queue_.text += scratch[static_cast<size_t>(k)];
    }
    span[kRenderedColumns] = queue_.text.size();
    queue_.spans.push_back(span);
    queue_.rows.push_back({c.objective, c.wall_time_s, c.thread, input_names, metric_names});
    ++pushed_;
    ++statistics_.cases;
    statistics_.render_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    wake = queue_.size() >= kBatchSize;
  }
  // The writer commits a full batch at once, or whatever is queued every
  // flush_interval_s: one transaction per batch, not per evaluation.
  if (wake) wake_.notify_one();
}

void CaseRecorder::Record(const RecordedCase& record, const Metrics* metrics) {
  Append(record, metrics != nullptr ? *metrics : record.metrics);
}

void CaseRecorder::RecordBatch(const std::vector<RecordedCase>& records) {
  for (const auto& r : records) Append(r, r.metrics);
}

void CaseRecorder::Flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::int64_t target = pushed_;
  flush_requested_ = true;
  wake_.notify_one();
  flushed_.wait(lock, [&] { return committed_.load() >= target || !writer_error_.empty(); });
  if (!writer_error_.empty()) Fail(path_, writer_error_);
}

void CaseRecorder::SetState(const std::string& key, const std::string& value) {
  Flush();
  std::lock_guard<std::mutex> lock(mutex_);  // the writer thread is idle now
  Statement s(db_, path_, "INSERT OR REPLACE INTO railopt_state(key, value) VALUES (?, ?)");
  s.Text(1, key);
  s.Text(2, value);
  s.Run();
}

std::optional<std::string> CaseRecorder::State(const std::string& key) {
  Flush();
  std::lock_guard<std::mutex> lock(mutex_);  // the writer thread is idle now
  return ReadState(db_, path_, key);
}

CaseRecorder::Statistics CaseRecorder::statistics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return statistics_;
}

namespace {
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Pages in the WAL after the writer's last commit (SQLite's WAL hook).
int CountWalPages(void* pages, sqlite3*, const char*, int count) {
  *static_cast<int*>(pages) = count;
  return SQLITE_OK;
}
}  // namespace

void CaseRecorder::WriterLoop() {
  // Checkpoints are the writer's, every kCheckpointPages (16 MiB at 64 KiB
  // pages) and after the committed batch has been reported (a Flush() does not
  // wait for one): SQLite's automatic checkpoint would run inside the commit.
  constexpr int kCheckpointPages = 256;
  int wal_pages = 0;
  sqlite3_wal_autocheckpoint(db_, 0);
  sqlite3_wal_hook(db_, CountWalPages, &wal_pages);
  try {  // the points already recorded (a resumed study)
    Statement points(db_, path_, "SELECT id, point FROM cases");
    while (points.Next()) {
      const auto* point = static_cast<const char*>(sqlite3_column_blob(points.stmt, 1));
      const auto size = static_cast<size_t>(sqlite3_column_bytes(points.stmt, 1));
      recorded_points_.emplace(Fnv1a(point, size), sqlite3_column_int64(points.stmt, 0));
    }
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_error_ = std::string("the case recorder stopped: ") + e.what();
  }
#ifdef __linux__
  // The lowest priority for this thread alone (Linux nice is per thread): the
  // evaluation threads keep the cores, and a commit runs in their idle moments
  // (between generations, at the end of a batch) instead of stalling a batch
  // whose other threads then wait at its barrier. Best effort: ignored if refused.
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
  (void)pthread_setname_np(pthread_self(), "railopt-writer");  // for top and perf
#endif
  const auto interval = std::chrono::duration<double>(options_.flush_interval_s);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait_for(lock, interval,
                   [this] { return stop_ || flush_requested_ || queue_.size() >= kBatchSize; });
    if (!queue_.empty()) {
      std::swap(batch_, queue_);  // queue_ takes the committed buffers back
      queue_.clear();
      // Every list, when some were registered since the last batch (rarely
      // after the first): the new ones are stored, and the view is remade.
      std::vector<std::vector<std::string>> name_sets;
      const size_t first_new_name_set = name_sets_in_database_;
      if (name_sets_.size() > name_sets_in_database_) name_sets = name_sets_;
      name_sets_in_database_ = name_sets_.size();
      lock.unlock();
      std::string error;
      try {
        // One transaction; producers keep pushing meanwhile.
        WriteBatch(batch_, name_sets, first_new_name_set);
      } catch (const std::exception& e) {
        // A full disk, a removed folder: the study goes on, the cases from here
        // are not recorded, and Flush() reports why (never a crash).
        error = e.what();
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      }
      lock.lock();
      if (!error.empty()) {
        writer_error_ = "the case recorder stopped: " + error;
        queue_.clear();
        batch_.clear();
        flushed_.notify_all();
        continue;
      }
      committed_ += static_cast<std::int64_t>(batch_.size());
      ++statistics_.transactions;
      statistics_.writer_cpu_s = ThreadCpuSeconds();
      batch_.clear();
      flushed_.notify_all();
      if (wal_pages >= kCheckpointPages) {
        lock.unlock();
        sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
        wal_pages = 0;
        lock.lock();
        ++statistics_.checkpoints;
        statistics_.writer_cpu_s = ThreadCpuSeconds();
      }
      continue;
    }
    flush_requested_ = false;
    flushed_.notify_all();
    if (stop_) return;
  }
}

namespace {
// The name lists from `first_new` on, and the view over all of them.
void WriteNameSets(sqlite3* db, const std::string& path, const NameSets& name_sets,
                   size_t first_new) {
  Statement names(db, path, "INSERT INTO name_sets(id, names) VALUES (?, ?)");
  for (size_t i = first_new; i < name_sets.size(); ++i) {
    names.Integer(1, static_cast<std::int64_t>(i) + 1);
    names.Text(2, NamesJson(name_sets[i]));
    if (sqlite3_step(names.stmt) != SQLITE_DONE) {
      Fail(path, std::string("case database error: ") + sqlite3_errmsg(db));
    }
    sqlite3_reset(names.stmt);
  }
  Exec(db, path, CaseValuesViewSql(name_sets));
}
}  // namespace

void CaseRecorder::WriteBatch(const Queue& batch,
                              const std::vector<std::vector<std::string>>& name_sets,
                              size_t first_new_name_set) {
  Exec(db_, path_, "BEGIN");
  if (!name_sets.empty()) WriteNameSets(db_, path_, name_sets, first_new_name_set);
  Statement insert(db_, path_,
                   "INSERT OR IGNORE INTO cases(point, input_names, inputs, status, reason,"
                   " metric_names, metrics, objective, objectives, constraints, equalities,"
                   " wall_time_s, thread, recorded_at)"
                   " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  // The batch's cases are committed together: one time stamp (Julian day, UTC).
  const double recorded_at =
      2440587.5 +
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count() /
          86400.0;
  Statement stored_point(db_, path_, "SELECT point FROM cases WHERE id = ?");
  std::int64_t duplicates = 0;
  // Whether the point (its bytes) is recorded already: its hash in the
  // writer's map, then the bytes compared exactly (a hash collision is no
  // duplicate).
  auto recorded = [&](std::uint64_t hash, const char* text, size_t size) {
    const auto [first, last] = recorded_points_.equal_range(hash);
    for (auto it = first; it != last; ++it) {
      stored_point.Integer(1, it->second);
      const bool same =
          sqlite3_step(stored_point.stmt) == SQLITE_ROW &&
          static_cast<size_t>(sqlite3_column_bytes(stored_point.stmt, 0)) == size &&
          (size == 0 || std::memcmp(sqlite3_column_blob(stored_point.stmt, 0), text, size) == 0);
      sqlite3_reset(stored_point.stmt);
      if (same) return true;
    }
    return false;
  };
  // Parameter index of each rendered column; status and reason are text, the
  // others blobs of doubles.
  constexpr int kParameter[kRenderedColumns] = {1, 3, 4, 5, 7, 9, 10, 11};
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& span = batch.spans[i];
    const char* point = batch.text.data() + span[0];
    const size_t point_size = span[1] - span[0];
    const std::uint64_t hash = Fnv1a(point, point_size);
    if (recorded(hash, point, point_size)) {  // evaluated twice: stored once
      ++duplicates;
      continue;
    }
    for (int k = 0; k < kRenderedColumns; ++k) {
      const size_t begin = span[static_cast<size_t>(k)], end = span[static_cast<size_t>(k) + 1];
      if (k == 2 || k == 3) {
        insert.StaticText(kParameter[k], batch.text.data() + begin, end - begin);
      } else {
        insert.StaticBlob(kParameter[k], batch.text.data() + begin, end - begin);
      }
    }
    insert.Integer(2, batch.rows[i].input_names);
    insert.Integer(6, batch.rows[i].metric_names);
    insert.Real(8, batch.rows[i].objective);
    insert.Real(12, batch.rows[i].wall_time_s);
    insert.Integer(13, batch.rows[i].thread);
    insert.Real(14, recorded_at);
    if (sqlite3_step(insert.stmt) != SQLITE_DONE) {
      Fail(path_, std::string("case database error: ") + sqlite3_errmsg(db_));
    }
    sqlite3_reset(insert.stmt);
    if (sqlite3_changes(db_) == 0) {  // the unique index refused it: recorded by another path
      ++duplicates;
      continue;
    }
    recorded_points_.emplace(hash, sqlite3_last_insert_rowid(db_));
  }
  Exec(db_, path_, "COMMIT");
  std::lock_guard<std::mutex> lock(mutex_);
  statistics_.duplicates += duplicates;
}

}  // namespace railopt::runner
