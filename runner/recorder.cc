#include "runner/recorder.h"

#include <sqlite3.h>
#ifdef __linux__
#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;
// 2: inputs and metrics as JSON arrays of values with their names stored once
// (table name_sets, view case_values); 1 stored a JSON object per case.
constexpr int kSchemaVersion = 2;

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

// The values of named values as a JSON array (their names are stored once, in
// name_sets: a metric name is ~25 bytes against ~19 for its value, so this
// halves what a case writes).
void AssignValues(std::string* out, const std::vector<std::pair<std::string, double>>& pairs) {
  out->assign(1, '[');
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i) *out += ',';
    AppendNumber(out, pairs[i].second);
  }
  *out += ']';
}

std::string NamesJson(const std::vector<std::string>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) {
    if (i) out += ',';
    AppendString(&out, names[i]);
  }
  return out + "]";
}

std::string QuotedIdentifier(const std::string& name) {
  std::string quoted = "\"";
  for (char ch : name) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

// The view case_values: the scalar columns of a case and one column per input
// and metric name, picked out of the case's value arrays by its name lists
// (a name in several lists: a CASE over the list ids). Names equal to a scalar
// column are left out; a name both an input and a metric reads the metric.
std::string CaseValuesViewSql(const std::vector<std::vector<std::string>>& name_sets) {
  static const std::set<std::string> kScalar = {"id",          "status", "reason",     "objective",
                                                "wall_time_s", "thread", "recorded_at"};
  std::map<std::string, std::vector<std::pair<size_t, size_t>>> where;  // name -> (id, index)
  for (size_t set = 0; set < name_sets.size(); ++set) {
    for (size_t i = 0; i < name_sets[set].size(); ++i) {
      where[name_sets[set][i]].emplace_back(set + 1, i);
    }
  }
  std::string sql =
      "DROP VIEW IF EXISTS case_values; CREATE VIEW case_values AS SELECT id, status, reason, "
      "objective, wall_time_s, thread, recorded_at";
  for (const auto& [name, places] : where) {
    if (kScalar.count(name)) continue;
    auto pick = [&places = places](const char* ids, const char* values) {
      std::string expr = std::string("CASE ") + ids;
      for (const auto& [id, index] : places) {
        expr += " WHEN " + std::to_string(id) + " THEN json_extract(" + values + ", '$[" +
                std::to_string(index) + "]')";
      }
      return expr + " END";
    };
    sql += ", coalesce(" + pick("metric_names", "metrics") + ", " + pick("input_names", "inputs") +
           ") AS " + QuotedIdentifier(name);
  }
  return sql + " FROM cases;";
}

EvaluationStatus StatusFromString(const std::string& text) {
  for (auto status : {EvaluationStatus::kOk, EvaluationStatus::kUnstable,
                      EvaluationStatus::kIntegratorFailure, EvaluationStatus::kNonFinite,
                      EvaluationStatus::kInfeasibleDesign, EvaluationStatus::kNotConverged}) {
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

using NameSets = std::vector<std::vector<std::string>>;  // id - 1 -> names

// Every name list, by id (ids are 1, 2, ... in registration order).
NameSets LoadNameSets(sqlite3* db, const std::string& path) {
  NameSets sets;
  Statement s(db, path, "SELECT id, names FROM name_sets ORDER BY id");
  while (sqlite3_step(s.stmt) == SQLITE_ROW) {
    if (sqlite3_column_int64(s.stmt, 0) != static_cast<std::int64_t>(sets.size()) + 1) {
      Fail(path, "corrupt case database: name_sets ids are not 1, 2, ...");
    }
    sets.push_back(nlohmann::json::parse(s.ColumnText(1)).get<std::vector<std::string>>());
  }
  return sets;
}

// A case's values (JSON array in `values_column`) paired with the names of the
// list in `id_column`.
std::vector<std::pair<std::string, double>> Named(const Statement& s, const NameSets& sets,
                                                  int id_column, int values_column) {
  const std::int64_t id = sqlite3_column_int64(s.stmt, id_column);
  const std::vector<double> values = Doubles(s.ColumnText(values_column));
  if (id < 1 || id > static_cast<std::int64_t>(sets.size()) ||
      sets[static_cast<size_t>(id - 1)].size() != values.size()) {
    Fail(s.path_, "corrupt case database: case " + std::to_string(sqlite3_column_int64(s.stmt, 0)) +
                      " has " + std::to_string(values.size()) + " values for name list " +
                      std::to_string(id));
  }
  std::vector<std::pair<std::string, double>> named;
  named.reserve(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    named.emplace_back(sets[static_cast<size_t>(id - 1)][i], values[i]);
  }
  return named;
}

RecordedCase CaseFromRow(const Statement& s, const NameSets& sets) {
  RecordedCase c;
  c.id = sqlite3_column_int64(s.stmt, 0);
  c.point = Doubles(s.ColumnText(1));
  c.inputs = Named(s, sets, 2, 3);
  c.status = StatusFromString(s.ColumnText(4));
  c.reason = s.ColumnText(5);
  for (auto& [name, value] : Named(s, sets, 6, 7)) c.metrics.Add(std::move(name), value);
  c.objective = sqlite3_column_double(s.stmt, 8);
  c.objectives = Doubles(s.ColumnText(9));
  c.constraints = Doubles(s.ColumnText(10));
  c.equalities = Doubles(s.ColumnText(11));
  c.wall_time_s = sqlite3_column_double(s.stmt, 12);
  c.thread = sqlite3_column_int(s.stmt, 13);
  return c;
}

const char* kCaseColumns =
    "id, point, input_names, inputs, status, reason, metric_names, metrics, objective, objectives,"
    " constraints, equalities, wall_time_s, thread";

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
    Exec(db, path,
         "CREATE TABLE railopt_meta(key TEXT PRIMARY KEY, value TEXT);"
         "CREATE TABLE railopt_state(key TEXT PRIMARY KEY, value TEXT);"
         "CREATE TABLE name_sets(id INTEGER PRIMARY KEY, names TEXT NOT NULL);"
         "CREATE TABLE cases(id INTEGER PRIMARY KEY, point TEXT NOT NULL,"
         " input_names INTEGER, inputs TEXT, status TEXT, reason TEXT, metric_names INTEGER,"
         " metrics TEXT, objective REAL, objectives TEXT, constraints TEXT, equalities TEXT,"
         " wall_time_s REAL, thread INTEGER, recorded_at REAL);" +
             CaseValuesViewSql({}));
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
    const NameSets sets = LoadNameSets(db, path);
    std::unique_ptr<CaseRecorder> recorder(
        new CaseRecorder(path, db, ReadMetadata(db, path), Options{}));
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
                           Options options)
    : path_(std::move(path)),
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
  thread_local std::array<std::string, kTextColumns> scratch;
  AssignNumbers(&scratch[0], c.point);
  AssignValues(&scratch[1], c.inputs);
  scratch[2] = ToString(c.status);
  scratch[3] = c.reason;
  AssignNumbers(&scratch[4], metrics.values());
  AssignNumbers(&scratch[5], c.objectives);
  AssignNumbers(&scratch[6], c.constraints);
  AssignNumbers(&scratch[7], c.equalities);
  bool wake = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!writer_error_.empty()) return;  // nothing more can be committed (Flush reports why)
    std::array<std::size_t, kTextColumns + 1> span;
    for (int k = 0; k < kTextColumns; ++k) {
      span[static_cast<size_t>(k)] = queue_.text.size();
      queue_.text += scratch[static_cast<size_t>(k)];
    }
    span[kTextColumns] = queue_.text.size();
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
  sqlite3_step(s.stmt);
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
    while (sqlite3_step(points.stmt) == SQLITE_ROW) {
      const std::string point = points.ColumnText(1);
      recorded_points_.emplace(Fnv1a(point.data(), point.size()),
                               sqlite3_column_int64(points.stmt, 0));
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

void CaseRecorder::WriteBatch(const Queue& batch,
                              const std::vector<std::vector<std::string>>& name_sets,
                              size_t first_new_name_set) {
  Exec(db_, path_, "BEGIN");
  if (!name_sets.empty()) {
    Statement names(db_, path_, "INSERT INTO name_sets(id, names) VALUES (?, ?)");
    for (size_t i = first_new_name_set; i < name_sets.size(); ++i) {
      names.Integer(1, static_cast<std::int64_t>(i) + 1);
      names.Text(2, NamesJson(name_sets[i]));
      if (sqlite3_step(names.stmt) != SQLITE_DONE) {
        Fail(path_, std::string("case database error: ") + sqlite3_errmsg(db_));
      }
      sqlite3_reset(names.stmt);
    }
    Exec(db_, path_, CaseValuesViewSql(name_sets));
  }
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
  // Whether the point (text) is recorded already: its hash in the writer's
  // map, then the text compared exactly (a hash collision is no duplicate).
  auto recorded = [&](std::uint64_t hash, const char* text, size_t size) {
    const auto [first, last] = recorded_points_.equal_range(hash);
    for (auto it = first; it != last; ++it) {
      stored_point.Integer(1, it->second);
      const bool same = sqlite3_step(stored_point.stmt) == SQLITE_ROW &&
                        static_cast<size_t>(sqlite3_column_bytes(stored_point.stmt, 0)) == size &&
                        std::memcmp(sqlite3_column_text(stored_point.stmt, 0), text, size) == 0;
      sqlite3_reset(stored_point.stmt);
      if (same) return true;
    }
    return false;
  };
  // Parameter index of each text column.
  constexpr int kParameter[kTextColumns] = {1, 3, 4, 5, 7, 9, 10, 11};
  for (size_t i = 0; i < batch.size(); ++i) {
    const auto& span = batch.spans[i];
    const char* point = batch.text.data() + span[0];
    const size_t point_size = span[1] - span[0];
    const std::uint64_t hash = Fnv1a(point, point_size);
    if (recorded(hash, point, point_size)) {  // evaluated twice: stored once
      ++duplicates;
      continue;
    }
    for (int k = 0; k < kTextColumns; ++k) {
      const size_t begin = span[static_cast<size_t>(k)], end = span[static_cast<size_t>(k) + 1];
      insert.StaticText(kParameter[k], batch.text.data() + begin, end - begin);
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
    recorded_points_.emplace(hash, sqlite3_last_insert_rowid(db_));
  }
  Exec(db_, path_, "COMMIT");
  std::lock_guard<std::mutex> lock(mutex_);
  statistics_.duplicates += duplicates;
}

std::vector<RecordedCase> CaseRecorder::LoadCases() const {
  const NameSets sets = LoadNameSets(db_, path_);
  Statement s(db_, path_, std::string("SELECT ") + kCaseColumns + " FROM cases ORDER BY id");
  std::vector<RecordedCase> cases;
  while (sqlite3_step(s.stmt) == SQLITE_ROW) cases.push_back(CaseFromRow(s, sets));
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
    // The view has one column per input and metric name, so a condition reads
    // naturally (`rms_front_accel_g < 0.05`).
    sql += " WHERE id IN (SELECT id FROM case_values WHERE " + where + ")";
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
  const NameSets sets = LoadNameSets(db_, path_);
  Statement s(db_, path_, sql);
  std::vector<RecordedCase> cases;
  while (sqlite3_step(s.stmt) == SQLITE_ROW) cases.push_back(CaseFromRow(s, sets));
  return cases;
}

}  // namespace railopt::runner
