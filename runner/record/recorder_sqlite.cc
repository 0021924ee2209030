#include "recorder_sqlite.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "case_blob.h"
#include <railopt/core/error.h>

namespace railopt::runner {

EvaluationStatus StatusFromString(const std::string& text) {
  return ParseEvaluationStatus(text).value_or(EvaluationStatus::kInfeasibleDesign);
}

namespace {

constexpr EnumName<StudyStatus> kStudyStatusNames[] = {{StudyStatus::kRunning, "running"},
                                                       {StudyStatus::kComplete, "complete"},
                                                       {StudyStatus::kInterrupted, "interrupted"},
                                                       {StudyStatus::kBudgetSpent, "budget-spent"}};

}  // namespace

const char* ToString(StudyStatus status) { return EnumToName(kStudyStatusNames, status); }

std::optional<StudyStatus> ParseStudyStatus(std::string_view text) {
  return EnumFromName(kStudyStatusNames, text);
}

const char* StopTermination(StudyStatus status) {
  switch (status) {
    case StudyStatus::kInterrupted:
      return "interrupted";
    case StudyStatus::kBudgetSpent:
      return "wall-time-budget";
    case StudyStatus::kRunning:
    case StudyStatus::kComplete:
      break;
  }
  RAILOPT_CHECK(false, std::string("a study ") + ToString(status) + " was not stopped");
  return "";
}

}  // namespace railopt::runner

namespace railopt::runner::recorder_detail {
namespace {

// A JSON array the recorder wrote; anything else is a damaged database.
nlohmann::json ParseArray(const std::string& path, const std::string& text) {
  nlohmann::json parsed = nlohmann::json::parse(text, nullptr, false);
  if (!parsed.is_array()) Fail(path, "corrupt case database: a stored list is not a JSON array");
  return parsed;
}

// A case's values (in `values_column`) and the name list (its id in
// `id_column`) they follow, checked to match.
struct NamedValues {
  const Metrics::NameList& names;
  const std::shared_ptr<const Metrics::NameList>& shared;
  std::vector<double> values;
};
NamedValues Named(const Statement& s, const SharedNameSets& sets, int id_column,
                  int values_column) {
  const std::int64_t id = sqlite3_column_int64(s.stmt, id_column);
  std::vector<double> values = ColumnDoubles(s, values_column);
  if (id < 1 || id > static_cast<std::int64_t>(sets.size()) ||
      sets[static_cast<size_t>(id - 1)]->size() != values.size()) {
    Fail(s.path_, "corrupt case database: case " + std::to_string(sqlite3_column_int64(s.stmt, 0)) +
                      " has " + std::to_string(values.size()) + " values for name list " +
                      std::to_string(id));
  }
  const auto& shared = sets[static_cast<size_t>(id - 1)];
  return {*shared, shared, std::move(values)};
}

}  // namespace

std::string QuotedIdentifier(const std::string& name) {
  std::string quoted = "\"";
  for (char ch : name) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::vector<double> ColumnDoubles(const Statement& s, int column) {
  switch (sqlite3_column_type(s.stmt, column)) {
    case SQLITE_NULL:
      return {};
    case SQLITE_BLOB: {
      const void* data = sqlite3_column_blob(s.stmt, column);  // before its size (SQLite's rule)
      const auto bytes = static_cast<size_t>(sqlite3_column_bytes(s.stmt, column));
      if (bytes % 8 != 0) Fail(s.path_, "corrupt case database: a stored list is not of doubles");
      return DoublesFromBlob(data, bytes);
    }
    default: {  // schema 2: a JSON array; "" (never written) is none
      const std::string text = s.ColumnText(column);
      std::vector<double> values;
      if (!text.empty() && !ParseJsonNumbers(text, &values))
        Fail(s.path_, "corrupt case database: a stored list is not a JSON array of numbers");
      return values;
    }
  }
}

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

sqlite3* OpenDatabase(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  // Serialized: the writer thread checkpoints while SetState() may write.
  if (sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "cannot open";
    sqlite3_close(db);
    Fail(path, "cannot open case database: " + message);
  }
  sqlite3_busy_timeout(db, 10000);
  RegisterCaseFunctions(db);  // the view case_values reads the blobs with railopt_value
  return db;
}

sqlite3* OpenDatabaseToRead(const std::string& path) {
  std::error_code error;
  if (std::filesystem::exists(path + "-wal", error))
    return OpenDatabase(path, SQLITE_OPEN_READONLY);
  // A URI file name: the path percent-encoded where a URI would read it
  // otherwise ('%', '?', '#').
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", static_cast<unsigned char>(c));
      uri += escaped;
    } else {
      uri += c;
    }
  }
  return OpenDatabase(uri + "?immutable=1", SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
}

int CheckSchema(sqlite3* db, const std::string& path) {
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
  const int step = sqlite3_step(stmt);
  if (step == SQLITE_ROW) version = sqlite3_column_int(stmt, 0);
  sqlite3_finalize(stmt);
  if (step != SQLITE_ROW || version == 0) {
    Fail(path, std::string("not a railopt case database, or a damaged one (no schema version: ") +
                   sqlite3_errstr(step) + ")");
  }
  if (version < kOldestReadableSchemaVersion || version > kSchemaVersion) {
    Fail(path, "case database schema version " + std::to_string(version) +
                   ", this railopt reads versions " + std::to_string(kOldestReadableSchemaVersion) +
                   " to " + std::to_string(kSchemaVersion));
  }
  return version;
}

// Every name list, by id (ids are 1, 2, ... in registration order).
NameSets LoadNameSets(sqlite3* db, const std::string& path) {
  NameSets sets;
  Statement s(db, path, "SELECT id, names FROM name_sets ORDER BY id");
  while (s.Next()) {
    if (sqlite3_column_int64(s.stmt, 0) != static_cast<std::int64_t>(sets.size()) + 1) {
      Fail(path, "corrupt case database: name_sets ids are not 1, 2, ...");
    }
    std::vector<std::string> names;
    for (const nlohmann::json& name : ParseArray(path, s.ColumnText(1))) {
      if (!name.is_string()) Fail(path, "corrupt case database: a stored name is not text");
      names.push_back(name.get<std::string>());
    }
    sets.push_back(std::move(names));
  }
  return sets;
}

SharedNameSets ShareNameSets(const std::string& path, const NameSets& sets) {
  SharedNameSets shared;
  shared.reserve(sets.size());
  for (const auto& names : sets) {
    if (std::set<std::string>(names.begin(), names.end()).size() != names.size())
      Fail(path, "corrupt case database: a name list repeats a name");
    shared.push_back(Metrics::MakeNameList(names));
  }
  return shared;
}

// The metrics follow their shared list (Metrics' constructor): a case read
// back allocates no name, and a study of a million cases loads in one vector
// of values a case instead of a string per metric.
RecordedCase CaseFromRow(const Statement& s, const SharedNameSets& sets) {
  RecordedCase c;
  c.id = sqlite3_column_int64(s.stmt, 0);
  c.point = ColumnDoubles(s, 1);
  const NamedValues inputs = Named(s, sets, 2, 3);
  c.inputs.reserve(inputs.values.size());
  for (size_t i = 0; i < inputs.values.size(); ++i)
    c.inputs.emplace_back(inputs.names[i], inputs.values[i]);
  c.status = StatusFromString(s.ColumnText(4));
  c.reason = s.ColumnText(5);
  const NamedValues metrics = Named(s, sets, 6, 7);
  c.metrics = Metrics(metrics.shared);
  for (size_t i = 0; i < metrics.values.size(); ++i)
    c.metrics.AddRecorded(metrics.names[i], metrics.values[i]);
  c.objective = sqlite3_column_double(s.stmt, 8);
  c.objectives = ColumnDoubles(s, 9);
  c.constraints = ColumnDoubles(s, 10);
  c.equalities = ColumnDoubles(s, 11);
  c.wall_time_s = sqlite3_column_double(s.stmt, 12);
  c.thread = sqlite3_column_int(s.stmt, 13);
  return c;
}

RecorderMetadata ReadMetadata(sqlite3* db, const std::string& path) {
  RecorderMetadata m;
  Statement s(db, path, "SELECT key, value FROM railopt_meta");
  while (s.Next()) {
    const std::string key = s.ColumnText(0), value = s.ColumnText(1);
    if (key == "study_path") m.study_path = value;
    if (key == "study_text") m.study_text = value;
    if (key == "study_hash") m.study_hash = value;
    if (key == "code_version") m.code_version = value;
    if (key == "kind") m.kind = value;
    if (key == "overrides") m.overrides = value;
    if (key == "seed") m.seed = std::strtoull(value.c_str(), nullptr, 10);
    if (key == "threads") m.threads = std::atoi(value.c_str());
  }
  if (m.study_path.empty() || m.study_hash.empty()) {
    // Created, but its study never recorded (the creating run failed at once):
    // nothing was evaluated into it.
    Fail(path,
         "holds no recorded study (its creation did not complete); "
         "start the study again with `railopt run ... --overwrite`");
  }
  return m;
}

std::optional<std::string> ReadState(sqlite3* db, const std::string& path, const std::string& key) {
  Statement s(db, path, "SELECT value FROM railopt_state WHERE key = ?");
  s.Text(1, key);
  if (s.Next()) return s.ColumnText(0);
  return std::nullopt;
}

}  // namespace railopt::runner::recorder_detail
