// Reading a study folder's case database (safe while a study writes it).
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include <railopt/core/error.h>
#include <railopt/runner/recorder.h>
#include <railopt/runner/recorder_sqlite.h>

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

namespace {

[[noreturn]] void BadCondition(const std::string& where, const std::string& message) {
  throw UserError(SourceLocation{"<command line --where>", 0}, "where",
                  "invalid condition '" + where + "': " + message);
}

// Whether `text` holds no statement (blanks and comments only).
bool OnlyComments(sqlite3* db, const char* text) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db, text, -1, &stmt, nullptr);
  const bool empty = rc == SQLITE_OK && stmt == nullptr;
  sqlite3_finalize(stmt);
  return empty;
}

// Checks that `where` is one condition over the view on its own: a text that
// closes the query's parenthesis and goes on ("0) UNION SELECT ...") would
// read rows that are not cases, and SQLite compiles only the first of several
// statements and ignores the rest.
// `shown`: the condition as the user wrote it, for the message.
void CheckCondition(sqlite3* db, const std::string& where, const std::string& shown) {
  // SQLite stops reading at a NUL: the rest would be ignored unseen.
  if (where.find('\0') != std::string::npos) BadCondition(shown, "a NUL character");
  const std::string sql = "SELECT id FROM case_values WHERE " + where;
  sqlite3_stmt* stmt = nullptr;
  const char* tail = nullptr;
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt, &tail);
  const std::string message = rc == SQLITE_OK ? "" : sqlite3_errmsg(db);
  const bool compiled = rc == SQLITE_OK && stmt != nullptr;
  sqlite3_finalize(stmt);
  if (rc != SQLITE_OK) BadCondition(shown, message);
  if (!compiled || !OnlyComments(db, tail)) BadCondition(shown, "not a single condition");
}

bool IdentifierCharacter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

bool PlainIdentifier(const std::string& name) {
  return !name.empty() && !(name[0] >= '0' && name[0] <= '9') &&
         std::all_of(name.begin(), name.end(), IdentifierCharacter);
}

}  // namespace

std::string QuoteColumnNames(const std::string& where, const std::vector<std::string>& names) {
  std::vector<std::string> special;  // names SQL would not read as one column
  for (const auto& name : std::set<std::string>(names.begin(), names.end())) {
    if (!PlainIdentifier(name)) special.push_back(name);
  }
  if (special.empty()) return where;
  // Longest first: rms@worn-120 before rms@worn.
  std::stable_sort(special.begin(), special.end(),
                   [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  std::string out;
  char quote = 0;  // the quote of the literal or quoted identifier being copied
  for (size_t i = 0; i < where.size();) {
    const char c = where[i];
    if (quote != 0 || c == '\'' || c == '"' || c == '`' || c == '[') {
      if (quote == 0)
        quote = c == '[' ? ']' : c;
      else if (c == quote)
        quote = 0;
      out += c;
      ++i;
      continue;
    }
    const bool at_start = i == 0 || !IdentifierCharacter(where[i - 1]);
    const auto match = std::find_if(special.begin(), special.end(), [&](const std::string& name) {
      const size_t end = i + name.size();
      return at_start && where.compare(i, name.size(), name) == 0 &&
             (end == where.size() || !IdentifierCharacter(where[end]) ||
              !IdentifierCharacter(name.back()));
    });
    if (match == special.end()) {
      out += c;
      ++i;
      continue;
    }
    out += '"' + *match + '"';  // names hold no '"' (scenario names are checked)
    i += match->size();
  }
  return out;
}

std::vector<RecordedCase> CaseReader::Cases(const std::string& condition) const {
  std::string sql = std::string("SELECT ") + kCaseColumns + " FROM cases";
  std::string where = condition;
  if (!where.empty()) {
    // Metric names of scenario studies (max(NAME), NAME@SCENARIO) read as
    // columns, as they are written.
    std::vector<std::string> names;
    for (const auto& set : LoadNameSets(db_, path_))
      names.insert(names.end(), set.begin(), set.end());
    where = QuoteColumnNames(where, names);
    CheckCondition(db_, where, condition);
    // The view has one column per input and metric name, so a condition reads
    // naturally (`rms_front_accel_g < 0.05`). The newline ends a trailing
    // `--` comment of the condition before the parenthesis.
    sql += " WHERE id IN (SELECT id FROM case_values WHERE " + where + "\n)";
  }
  sql += " ORDER BY id";
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    sqlite3_finalize(stmt);
    BadCondition(condition, message);
  }
  sqlite3_finalize(stmt);
  const NameSets sets = LoadNameSets(db_, path_);
  Statement s(db_, path_, sql);
  std::vector<RecordedCase> cases;
  if (where.empty()) {
    while (s.Next()) cases.push_back(CaseFromRow(s, sets));
    return cases;
  }
  // An error while SQLite evaluates the condition (an integer overflow in
  // abs(), malformed JSON given to a JSON function) is the condition's; it
  // must not read as fewer cases, nor as a damaged file.
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(s.stmt)) == SQLITE_ROW) cases.push_back(CaseFromRow(s, sets));
  if (rc != SQLITE_DONE) BadCondition(condition, sqlite3_errmsg(db_));
  return cases;
}

}  // namespace railopt::runner
