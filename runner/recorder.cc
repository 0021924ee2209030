#include "runner/recorder.h"

#include <sqlite3.h>
#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;
constexpr int kSchemaVersion = 1;

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw UserError(SourceLocation{path, 0}, "", what);
}

void Exec(sqlite3* db, const std::string& path, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string text = message ? message : "unknown error";
    sqlite3_free(message);
    Fail(path, "case database error: " + text + " (in: " + sql.substr(0, 60) + ")");
  }
}

struct Statement {
  Statement(sqlite3* db, const std::string& path, const std::string& sql) : path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      Fail(path, std::string("case database error: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  void Text(int index, const std::string& value) {
    sqlite3_bind_text(stmt, index, value.c_str(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  }
  // Text that outlives the step (no copy by SQLite).
  void StaticText(int index, const char* text, size_t size) {
    sqlite3_bind_text(stmt, index, text, static_cast<int>(size), SQLITE_STATIC);
  }
  void Real(int index, double value) { sqlite3_bind_double(stmt, index, value); }
  void Integer(int index, std::int64_t value) { sqlite3_bind_int64(stmt, index, value); }
  std::string ColumnText(int index) const {
    const unsigned char* text = sqlite3_column_text(stmt, index);
    return text ? reinterpret_cast<const char*>(text) : "";
  }
  sqlite3_stmt* stmt = nullptr;
  std::string path_;
};

sqlite3* OpenDatabase(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  // Serialized: the writer thread checkpoints while SetState() may write.
  if (sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "cannot open";
    sqlite3_close(db);
    Fail(path, "cannot open case database: " + message);
  }
  sqlite3_busy_timeout(db, 10000);
  return db;
}

// Checks that `db` is a railopt case database of a schema this code reads.
void CheckSchema(sqlite3* db, const std::string& path) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(
      db, "SELECT value FROM railopt_meta WHERE key = 'schema_version'", -1, &stmt, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_finalize(stmt);
    if (message.find("not a database") != std::string::npos ||
        message.find("malformed") != std::string::npos) {
      Fail(path, "not a case database (the file is corrupt or not SQLite): " + message);
    }
    Fail(path, "not a railopt case database (" + message + ")");
  }
  int version = 0;
  if (sqlite3_step(stmt) == SQLITE_ROW) version = sqlite3_column_int(stmt, 0);
  sqlite3_finalize(stmt);
  if (version != kSchemaVersion) {
    Fail(path, "case database schema version " + std::to_string(version) + ", this railopt reads " +
                   std::to_string(kSchemaVersion));
  }
}

// Fast JSON writers for the hot path (every evaluation is serialized once):
// std::to_chars gives the shortest text that reads back to the same double.
void AppendNumber(std::string* out, double value) {
  if (!std::isfinite(value)) {
    *out += "null";
    return;
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out->append(buffer, result.ptr);
}

void AppendString(std::string* out, const std::string& text) {
  *out += '"';
  for (char c : text) {
    if (c == '"' || c == '\\') *out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;  // names never hold control characters
    *out += c;
  }
  *out += '"';
}

// The JSON texts into *out, reusing its capacity (the recorder recycles its
// row buffers: no allocation per case in steady state).
void AssignNumbers(std::string* out, const std::vector<double>& values) {
  out->assign(1, '[');
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) *out += ',';
    AppendNumber(out, values[i]);
  }
  *out += ']';
}

template <typename Pairs>
void AssignObject(std::string* out, const Pairs& pairs) {
  out->assign(1, '{');
  bool first = true;
  for (const auto& [key, value] : pairs) {
    if (!first) *out += ',';
    first = false;
    AppendString(out, key);
    *out += ':';
    AppendNumber(out, value);
  }
  *out += '}';
}

EvaluationStatus StatusFromString(const std::string& text) {
  for (auto status :
       {EvaluationStatus::kOk, EvaluationStatus::kUnstable, EvaluationStatus::kIntegratorFailure,
        EvaluationStatus::kNonFinite, EvaluationStatus::kInfeasibleDesign}) {
    if (text == ToString(status)) return status;
  }
  return EvaluationStatus::kInfeasibleDesign;
}

std::vector<double> Doubles(const std::string& text) {
  if (text.empty()) return {};
  std::vector<double> out;
  const nlohmann::json parsed = nlohmann::json::parse(text);
  for (size_t i = 0; i < parsed.size(); ++i) {
    out.push_back(parsed[i].is_null() ? std::numeric_limits<double>::quiet_NaN()
                                      : parsed[i].get<double>());
  }
  return out;
}

RecordedCase CaseFromRow(const Statement& s) {
  RecordedCase c;
  c.id = sqlite3_column_int64(s.stmt, 0);
  c.point = Doubles(s.ColumnText(1));
  const nlohmann::json inputs = nlohmann::json::parse(s.ColumnText(2));
  for (auto it = inputs.begin(); it != inputs.end(); ++it) {
    c.inputs.emplace_back(it.key(), it.value().get<double>());
  }
  c.status = StatusFromString(s.ColumnText(3));
  c.reason = s.ColumnText(4);
  const std::string metrics = s.ColumnText(5);
  if (!metrics.empty()) {
    const nlohmann::json parsed = nlohmann::json::parse(metrics);
    for (auto it = parsed.begin(); it != parsed.end(); ++it) {
      c.metrics.Add(it.key(), it.value().is_null() ? std::numeric_limits<double>::quiet_NaN()
                                                   : it.value().get<double>());
    }
  }
  c.objective = sqlite3_column_double(s.stmt, 6);
  c.objectives = Doubles(s.ColumnText(7));
  c.constraints = Doubles(s.ColumnText(8));
  c.equalities = Doubles(s.ColumnText(9));
  c.wall_time_s = sqlite3_column_double(s.stmt, 10);
  c.thread = sqlite3_column_int(s.stmt, 11);
  return c;
}

const char* kCaseColumns =
    "id, point, inputs, status, reason, metrics, objective, objectives, constraints, equalities, "
    "wall_time_s, thread";

RecorderMetadata ReadMetadata(sqlite3* db, const std::string& path) {
  RecorderMetadata m;
  Statement s(db, path, "SELECT key, value FROM railopt_meta");
  while (sqlite3_step(s.stmt) == SQLITE_ROW) {
    const std::string key = s.ColumnText(0), value = s.ColumnText(1);
    if (key == "study_path") m.study_path = value;
    if (key == "study_text") m.study_text = value;
    if (key == "study_hash") m.study_hash = value;
    if (key == "code_version") m.code_version = value;
    if (key == "kind") m.kind = value;
    if (key == "overrides") m.overrides = value;
    if (key == "seed") m.seed = std::stoull(value);
    if (key == "threads") m.threads = std::stoi(value);
  }
  return m;
}

}  // namespace

std::string DatabasePath(const std::string& directory) {
  return (fs::path(directory) / "cases.sqlite").string();
}

std::string ContentHash(const std::string& text) {
  auto fnv = [&text](std::uint64_t basis) {
    std::uint64_t h = basis;
    for (unsigned char c : text) {
      h ^= c;
      h *= 1099511628211ULL;
    }
    return h;
  };
  char out[40];
  std::snprintf(out, sizeof out, "%016llx%016llx",
                static_cast<unsigned long long>(fnv(14695981039346656037ULL)),
                static_cast<unsigned long long>(fnv(0x84222325cbf29ce4ULL)));
  return out;
}

std::unique_ptr<CaseRecorder> CaseRecorder::Create(const std::string& directory,
                                                   const RecorderMetadata& metadata, bool overwrite,
                                                   Options options) {
  const std::string path = DatabasePath(directory);
  std::error_code error;
  fs::create_directories(directory, error);
  if (error) Fail(directory, "cannot create the study folder: " + error.message());
  if (fs::exists(path)) {
    if (!overwrite) {
      Fail(directory, "this folder already holds a study's case database; use `railopt resume " +
                          directory + "` to continue it, or --overwrite to start again");
    }
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix, error);
  }
  sqlite3* db = OpenDatabase(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  try {
    // 64 KiB pages (set before the first table): a case row is ~1.3 KB and a
    // study writes tens of MB, which the default 4 KiB pages turn into ~50 000
    // page writes (WAL and checkpoint) for 20 000 cases.
    Exec(db, path, "PRAGMA page_size=65536");
    Exec(db, path, "PRAGMA journal_mode=WAL");
    Exec(db, path, "PRAGMA synchronous=NORMAL");
    Exec(
        db, path,
        "CREATE TABLE railopt_meta(key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE railopt_state(key TEXT PRIMARY KEY, value TEXT);"
        "CREATE TABLE cases(id INTEGER PRIMARY KEY AUTOINCREMENT, point TEXT NOT NULL UNIQUE,"
        " inputs TEXT, status TEXT, reason TEXT, metrics TEXT, objective REAL, objectives TEXT,"
        " constraints TEXT, equalities TEXT, wall_time_s REAL, thread INTEGER, recorded_at REAL);");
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
      sqlite3_step(insert.stmt);
      sqlite3_reset(insert.stmt);
    }
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
  return std::unique_ptr<CaseRecorder>(new CaseRecorder(path, db, metadata, options));
}

std::unique_ptr<CaseRecorder> CaseRecorder::OpenForResume(const std::string& directory) {
  const std::string path = DatabasePath(directory);
  if (!fs::exists(path)) Fail(directory, "no case database (cases.sqlite) in this folder");
  sqlite3* db = OpenDatabase(path, SQLITE_OPEN_READWRITE);
  try {
    CheckSchema(db, path);
    Exec(db, path, "PRAGMA journal_mode=WAL");
    return std::unique_ptr<CaseRecorder>(
        new CaseRecorder(path, db, ReadMetadata(db, path), Options{}));
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

CaseRecorder::CaseRecorder(std::string path, sqlite3* db, RecorderMetadata metadata,
                           Options options)
    : path_(std::move(path)), db_(db), metadata_(std::move(metadata)), options_(options) {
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

void CaseRecorder::Append(const RecordedCase& c, const Metrics& metrics) {
  // The columns rendered into this thread's scratch (capacity kept), then
  // copied into the shared buffer under the lock.
  thread_local std::array<std::string, kTextColumns> scratch;
  AssignNumbers(&scratch[0], c.point);
  AssignObject(&scratch[1], c.inputs);
  scratch[2] = ToString(c.status);
  scratch[3] = c.reason;
  AssignObject(&scratch[4], metrics.items());
  AssignNumbers(&scratch[5], c.objectives);
  AssignNumbers(&scratch[6], c.constraints);
  AssignNumbers(&scratch[7], c.equalities);
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::array<std::size_t, kTextColumns + 1> span;
    for (int k = 0; k < kTextColumns; ++k) {
      span[static_cast<size_t>(k)] = queue_.text.size();
      queue_.text += scratch[static_cast<size_t>(k)];
    }
    span[kTextColumns] = queue_.text.size();
    queue_.spans.push_back(span);
    queue_.rows.push_back({c.objective, c.wall_time_s, c.thread});
    ++pushed_;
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
  flushed_.wait(lock, [&] { return committed_.load() >= target; });
}

void CaseRecorder::SetState(const std::string& key, const std::string& value) {
  Flush();
  std::lock_guard<std::mutex> lock(mutex_);  // the writer thread is idle now
  Statement s(db_, path_, "INSERT OR REPLACE INTO railopt_state(key, value) VALUES (?, ?)");
  s.Text(1, key);
  s.Text(2, value);
  sqlite3_step(s.stmt);
}

namespace {
// Pages in the WAL after the writer's last commit (SQLite's WAL hook).
int CountWalPages(void* pages, sqlite3*, const char*, int count) {
  *static_cast<int*>(pages) = count;
  return SQLITE_OK;
}
}  // namespace

void CaseRecorder::WriterLoop() {
  // Checkpoints are the writer's, every kCheckpointPages (4 MiB at 64 KiB
  // pages) and after the committed batch has been reported (a Flush() does not
  // wait for one): SQLite's automatic checkpoint would run inside the commit.
  constexpr int kCheckpointPages = 64;
  int wal_pages = 0;
  sqlite3_wal_autocheckpoint(db_, 0);
  sqlite3_wal_hook(db_, CountWalPages, &wal_pages);
#ifdef __linux__
  // The lowest priority for this thread alone (Linux nice is per thread): the
  // evaluation threads keep the cores, and a commit runs in their idle moments
  // (between generations, at the end of a batch) instead of stalling a batch
  // whose other threads then wait at its barrier. Best effort: ignored if refused.
  (void)setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19);
#endif
  const auto interval = std::chrono::duration<double>(options_.flush_interval_s);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait_for(lock, interval,
                   [this] { return stop_ || flush_requested_ || queue_.size() >= kBatchSize; });
    if (!queue_.empty()) {
      std::swap(batch_, queue_);  // queue_ takes the committed buffers back
      queue_.clear();
      lock.unlock();
      WriteBatch(batch_);  // one transaction; producers keep pushing meanwhile
      lock.lock();
      committed_ += static_cast<std::int64_t>(batch_.size());
      batch_.clear();
      flushed_.notify_all();
      if (wal_pages >= kCheckpointPages) {
        lock.unlock();
        sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
        wal_pages = 0;
        lock.lock();
      }
      continue;
    }
    flush_requested_ = false;
    flushed_.notify_all();
    if (stop_) return;
  }
}

void CaseRecorder::WriteBatch(const Queue& batch) {
  Exec(db_, path_, "BEGIN");
  Statement insert(db_, path_,
                   "INSERT OR IGNORE INTO cases(point, inputs, status, reason, metrics, objective,"
                   " objectives, constraints, equalities, wall_time_s, thread, recorded_at)"
                   " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, julianday('now'))");
  // Parameter index of each text column (objective is parameter 6).
  constexpr int kParameter[kTextColumns] = {1, 2, 3, 4, 5, 7, 8, 9};
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& span = batch.spans[i];
    for (int k = 0; k < kTextColumns; ++k) {
      const size_t begin = span[static_cast<size_t>(k)], end = span[static_cast<size_t>(k) + 1];
      insert.StaticText(kParameter[k], batch.text.data() + begin, end - begin);
    }
    insert.Real(6, batch.rows[i].objective);
    insert.Real(10, batch.rows[i].wall_time_s);
    insert.Integer(11, batch.rows[i].thread);
    sqlite3_step(insert.stmt);
    sqlite3_reset(insert.stmt);
  }
  Exec(db_, path_, "COMMIT");
}

std::vector<RecordedCase> CaseRecorder::LoadCases() const {
  Statement s(db_, path_, std::string("SELECT ") + kCaseColumns + " FROM cases ORDER BY id");
  std::vector<RecordedCase> cases;
  while (sqlite3_step(s.stmt) == SQLITE_ROW) cases.push_back(CaseFromRow(s));
  return cases;
}

std::unique_ptr<CaseReader> CaseReader::Open(const std::string& directory) {
  const std::string path = DatabasePath(directory);
  if (!fs::exists(path)) Fail(directory, "no case database (cases.sqlite) in this folder");
  sqlite3* db = OpenDatabase(path, SQLITE_OPEN_READONLY);
  try {
    CheckSchema(db, path);
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
  return std::unique_ptr<CaseReader>(new CaseReader(db, path));
}

CaseReader::CaseReader(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
CaseReader::~CaseReader() { sqlite3_close(db_); }

RecorderMetadata CaseReader::metadata() const { return ReadMetadata(db_, path_); }

std::optional<std::string> CaseReader::State(const std::string& key) const {
  Statement s(db_, path_, "SELECT value FROM railopt_state WHERE key = ?");
  s.Text(1, key);
  if (sqlite3_step(s.stmt) == SQLITE_ROW) return s.ColumnText(0);
  return std::nullopt;
}

std::int64_t CaseReader::Count() const {
  Statement s(db_, path_, "SELECT COUNT(*) FROM cases");
  return sqlite3_step(s.stmt) == SQLITE_ROW ? sqlite3_column_int64(s.stmt, 0) : 0;
}

std::vector<RecordedCase> CaseReader::Cases(const std::string& where) const {
  std::string sql = std::string("SELECT ") + kCaseColumns + " FROM cases";
  if (!where.empty()) {
    // One column per input and metric name, so a condition reads naturally.
    std::set<std::string> names;
    for (const char* column : {"inputs", "metrics"}) {
      Statement keys(
          db_, path_,
          std::string("SELECT DISTINCT j.key FROM cases, json_each(cases.") + column + ") AS j");
      while (sqlite3_step(keys.stmt) == SQLITE_ROW) names.insert(keys.ColumnText(0));
    }
    std::string flat = "SELECT c.*";
    for (const auto& name : names) {
      std::string quoted;
      for (char ch : name) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      flat += ", coalesce(json_extract(c.metrics, '$.\"" + quoted +
              "\"'), json_extract(c.inputs, '$.\"" + quoted + "\"')) AS \"" + quoted + "\"";
    }
    flat += " FROM cases AS c";
    sql = std::string("SELECT ") + kCaseColumns + " FROM (" + flat + ") WHERE " + where;
  }
  sql += " ORDER BY id";
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_finalize(stmt);
    throw UserError(SourceLocation{"<command line --where>", 0}, "where",
                    "invalid condition '" + where + "': " + message);
  }
  sqlite3_finalize(stmt);
  Statement s(db_, path_, sql);
  std::vector<RecordedCase> cases;
  while (sqlite3_step(s.stmt) == SQLITE_ROW) cases.push_back(CaseFromRow(s));
  return cases;
}

}  // namespace railopt::runner
