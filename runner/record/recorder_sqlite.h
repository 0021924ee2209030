// The SQLite side of the case database that the writer (recorder.cc) and the
// reader (case_reader.cc) share: the schema version, statements, opening and
// checking a database, and reading cases and metadata back. Internal to
// runner/.
#pragma once

#include <sqlite3.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <railopt/runner/record/recorder.h>

namespace railopt::runner::recorder_detail {

// 3: every list of numbers of a case as a blob of little-endian float64
// (case_blob.h); 2: as JSON arrays of values, with their names stored once
// (table name_sets, view case_values), read as it is and migrated to 3 when a
// study is resumed; 1 stored a JSON object per case (refused).
constexpr int kSchemaVersion = 3;
constexpr int kOldestReadableSchemaVersion = 2;

[[noreturn]] void Fail(const std::string& path, const std::string& what);
void Exec(sqlite3* db, const std::string& path, const std::string& sql);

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
  // Bytes that outlive the step (no copy by SQLite); a zero-length blob, not
  // NULL, for none.
  void StaticBlob(int index, const char* bytes, size_t size) {
    sqlite3_bind_blob(stmt, index, size > 0 ? bytes : "", static_cast<int>(size), SQLITE_STATIC);
  }
  void Real(int index, double value) { sqlite3_bind_double(stmt, index, value); }
  void Integer(int index, std::int64_t value) { sqlite3_bind_int64(stmt, index, value); }
  // Steps to the next row: true for a row, false once done. Any other outcome
  // (a corrupt or truncated file, an I/O error) is a UserError naming the
  // database: a damaged database is never read as a shorter one.
  bool Next() {
    const int rc = sqlite3_step(stmt);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(path_, std::string("case database unreadable (") + sqlite3_errstr(rc) +
                    "): the file is damaged; it is left as it is");
  }
  // Steps a statement that returns no row (an insert); UserError otherwise.
  void Run() {
    if (Next()) Fail(path_, "case database error: a statement returned rows");
  }
  std::string ColumnText(int index) const {
    const unsigned char* text = sqlite3_column_text(stmt, index);
    return text ? reinterpret_cast<const char*>(text) : "";
  }
  sqlite3_stmt* stmt = nullptr;
  std::string path_;
};

// `name` as an SQL identifier in double quotes (a '"' in it doubled).
std::string QuotedIdentifier(const std::string& name);

sqlite3* OpenDatabase(const std::string& path, int flags);
// Opens `path` to read without writing anything into its folder: a database
// with a write-ahead log beside it (a study writing it, or one killed while it
// did) through SQLite's WAL reader; one without (fully checkpointed, no writer
// has it open: a WAL writer keeps its -wal file while open) as immutable, so
// that SQLite creates no -wal and -shm files beside it.
sqlite3* OpenDatabaseToRead(const std::string& path);

// Checks that `db` is a railopt case database of a schema this code reads
// (kOldestReadableSchemaVersion to kSchemaVersion); returns its version.
int CheckSchema(sqlite3* db, const std::string& path);

using NameSets = std::vector<std::vector<std::string>>;  // id - 1 -> names
// Every name list, by id (ids are 1, 2, ... in registration order).
NameSets LoadNameSets(sqlite3* db, const std::string& path);

// case_schema.cc: the CREATE TABLE statement of the cases table (schema 3)
// under the name `table`; the statements that (re)make the view case_values
// over `name_sets`; and the migration of a schema-2 database to schema 3 in
// one transaction (UserError naming `path` if it fails; nothing is changed).
std::string CasesTableSql(const std::string& table);
std::string CaseValuesViewSql(const NameSets& name_sets);
void MigrateToBinary(sqlite3* db, const std::string& path, const NameSets& sets);

// The columns CaseFromRow reads, in order.
inline constexpr const char* kCaseColumns =
    "id, point, input_names, inputs, status, reason, metric_names, metrics, objective, objectives,"
    " constraints, equalities, wall_time_s, thread";

// The numbers of column `column` of the statement's row: a blob (schema 3),
// a JSON array (schema 2, null: NaN) or NULL (none). Anything else is a
// damaged database (UserError naming the statement's database).
std::vector<double> ColumnDoubles(const Statement& s, int column);
// The name lists as cases read back share them (one copy each, not one a case).
using SharedNameSets = std::vector<std::shared_ptr<const Metrics::NameList>>;
SharedNameSets ShareNameSets(const std::string& path, const NameSets& sets);
RecordedCase CaseFromRow(const Statement& s, const SharedNameSets& sets);
RecorderMetadata ReadMetadata(sqlite3* db, const std::string& path);
// A study-level state entry (CaseRecorder::SetState), or nullopt.
std::optional<std::string> ReadState(sqlite3* db, const std::string& path, const std::string& key);

}  // namespace railopt::runner::recorder_detail
