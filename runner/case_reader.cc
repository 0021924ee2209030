// Reading a study folder's case database (safe while a study writes it).
#include <sqlite3.h>

#include <filesystem>

#include "core/error.h"
#include "runner/recorder.h"
#include "runner/recorder_sqlite.h"

namespace railopt::runner {

using namespace recorder_detail;

std::vector<RecordedCase> CaseRecorder::LoadCases() const {
  const NameSets sets = LoadNameSets(db_, path_);
  Statement s(db_, path_, std::string("SELECT ") + kCaseColumns + " FROM cases ORDER BY id");
  std::vector<RecordedCase> cases;
  while (s.Next()) cases.push_back(CaseFromRow(s, sets));
  return cases;
}

std::unique_ptr<CaseReader> CaseReader::Open(const std::string& directory) {
  const std::string path = DatabasePath(directory);
  if (!std::filesystem::exists(path))
    Fail(directory, "no case database (cases.sqlite) in this folder");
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
  return ReadState(db_, path_, key);
}

std::int64_t CaseReader::Count() const {
  Statement s(db_, path_, "SELECT COUNT(*) FROM cases");
  return s.Next() ? sqlite3_column_int64(s.stmt, 0) : 0;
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
  while (s.Next()) cases.push_back(CaseFromRow(s, sets));
  return cases;
}

}  // namespace railopt::runner
