// Reading a study folder's case database (safe while a study writes it).
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "recorder_sqlite.h"
#include <railopt/core/error.h>
#include <railopt/runner/record/recorder.h>

namespace railopt::runner {

using namespace recorder_detail;

void CaseRecorder::ForEachRecordedCase(const std::function<void(RecordedCase&&)>& visit) const {
  const SharedNameSets sets = ShareNameSets(path_, LoadNameSets(db_, path_));
  Statement s(db_, path_, std::string("SELECT ") + kCaseColumns + " FROM cases ORDER BY id");
  while (s.Next()) visit(CaseFromRow(s, sets));
}

std::unique_ptr<CaseReader> CaseReader::Open(const std::string& directory) {
  return OpenWith(directory,
                  [](const std::string& path) { return OpenDatabase(path, SQLITE_OPEN_READONLY); });
}

std::unique_ptr<CaseReader> CaseReader::OpenToRead(const std::string& directory) {
  return OpenWith(directory, OpenDatabaseToRead);
}

std::unique_ptr<CaseReader> CaseReader::OpenWith(const std::string& directory,
                                                 sqlite3* (*open)(const std::string&)) {
  const std::string path = DatabasePath(directory);
  if (!std::filesystem::exists(path))
    Fail(directory, "no case database (cases.sqlite) in this folder");
  sqlite3* db = open(path);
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

std::int64_t CaseReader::LastId() const {
  Statement s(db_, path_, "SELECT max(id) FROM cases");
  return s.Next() ? sqlite3_column_int64(s.stmt, 0) : 0;
}

std::vector<std::string> CaseReader::ColumnNames() const {
  std::vector<std::string> names = {"id", "status", "reason", "objective", "wall_time_s", "thread"};
  std::set<std::string> seen(names.begin(), names.end());
  seen.insert("recorded_at");  // a column of the view, not a case's value
  for (const auto& set : LoadNameSets(db_, path_)) {
    for (const auto& name : set) {
      if (seen.insert(name).second) names.push_back(name);
    }
  }
  return names;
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
  std::vector<RecordedCase> cases;
  ForEachCase(condition, [&cases](RecordedCase&& c) { cases.push_back(std::move(c)); });
  return cases;
}

void CaseReader::ForEachCase(const std::string& condition,
                             const std::function<void(RecordedCase&&)>& visit) const {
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
  const SharedNameSets sets = ShareNameSets(path_, LoadNameSets(db_, path_));
  Statement s(db_, path_, sql);
  if (where.empty()) {
    while (s.Next()) visit(CaseFromRow(s, sets));
    return;
  }
  // An error while SQLite evaluates the condition (an integer overflow in
  // abs(), malformed JSON given to a JSON function) is the condition's; it
  // must not read as fewer cases, nor as a damaged file.
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(s.stmt)) == SQLITE_ROW) visit(CaseFromRow(s, sets));
  if (rc != SQLITE_DONE) BadCondition(condition, sqlite3_errmsg(db_));
}

namespace {

// The ids of `sql` (one column), in its order; an error while SQLite evaluates
// the condition is the condition's (as in Cases).
std::vector<std::int64_t> ConditionIds(sqlite3* db, const std::string& sql,
                                       const std::string& condition, std::int64_t limit,
                                       std::int64_t offset) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_finalize(stmt);
    BadCondition(condition, message);
  }
  sqlite3_bind_int64(stmt, 1, limit);
  sqlite3_bind_int64(stmt, 2, offset);
  std::vector<std::int64_t> ids;
  int rc = SQLITE_ROW;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) ids.push_back(sqlite3_column_int64(stmt, 0));
  const std::string message = rc == SQLITE_DONE ? "" : sqlite3_errmsg(db);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) BadCondition(condition, message);
  return ids;
}

}  // namespace

CasePage CaseReader::Page(const CaseQuery& query) const {
  const std::vector<std::string> columns = ColumnNames();
  if (std::find(columns.begin(), columns.end(), query.order_by) == columns.end()) {
    throw UserError(SourceLocation{path_, 0}, "order_by",
                    "no column '" + query.order_by + "' to order the cases by");
  }
  CasePage page;
  std::string where = query.where;
  if (!where.empty()) {
    where = QuoteColumnNames(where, columns);
    CheckCondition(db_, where, query.where);
  }
  // The newline ends a trailing `--` comment of the condition.
  const std::string filter = where.empty() ? "" : " WHERE (" + where + "\n)";
  if (where.empty()) {
    page.matching = LastId();
  } else {
    const auto counted =
        ConditionIds(db_, "SELECT count(*) FROM case_values" + filter + " LIMIT ?1 OFFSET ?2",
                     query.where, 1, 0);
    page.matching = counted.empty() ? 0 : counted.front();
  }
  // Ordered by id alone, the table's own order; by another column, the view's.
  const std::string order = query.order_by == "id" ? std::string("id")
                                                   : QuotedIdentifier(query.order_by) +
                                                         (query.descending ? " DESC" : "") + ", id";
  const std::string from = where.empty() && query.order_by == "id" ? "cases" : "case_values";
  const std::vector<std::int64_t> ids = ConditionIds(
      db_,
      "SELECT id FROM " + from + filter + " ORDER BY " + order +
          (query.order_by == "id" && query.descending ? " DESC" : "") + " LIMIT ?1 OFFSET ?2",
      query.where, std::max<std::int64_t>(query.limit, 0), std::max<std::int64_t>(query.offset, 0));
  std::vector<RecordedCase> cases = CasesWithIds(ids);
  std::map<std::int64_t, size_t> position;
  for (size_t i = 0; i < ids.size(); ++i) position[ids[i]] = i;
  std::sort(cases.begin(), cases.end(), [&](const RecordedCase& a, const RecordedCase& b) {
    return position[a.id] < position[b.id];
  });
  page.cases = std::move(cases);
  return page;
}

std::vector<RecordedCase> CaseReader::CasesWithIds(const std::vector<std::int64_t>& ids) const {
  std::vector<RecordedCase> cases;
  if (ids.empty()) return cases;
  const SharedNameSets sets = ShareNameSets(path_, LoadNameSets(db_, path_));
  constexpr size_t kChunk = 500;  // ids in one statement's IN list
  for (size_t start = 0; start < ids.size(); start += kChunk) {
    std::string list;
    for (size_t i = start; i < std::min(ids.size(), start + kChunk); ++i) {
      if (i != start) list += ',';
      list += std::to_string(ids[i]);
    }
    Statement s(db_, path_,
                std::string("SELECT ") + kCaseColumns + " FROM cases WHERE id IN (" + list + ")");
    while (s.Next()) cases.push_back(CaseFromRow(s, sets));
  }
  std::sort(cases.begin(), cases.end(),
            [](const RecordedCase& a, const RecordedCase& b) { return a.id < b.id; });
  return cases;
}

std::vector<CaseOutcome> CaseReader::Outcomes(std::int64_t after_id, std::int64_t limit) const {
  Statement s(db_, path_,
              "SELECT id, status, objective, objectives, constraints, equalities, recorded_at"
              " FROM cases WHERE id > ?1 ORDER BY id LIMIT ?2");
  s.Integer(1, after_id);
  s.Integer(2, limit);
  std::vector<CaseOutcome> outcomes;
  while (s.Next()) {
    CaseOutcome& o = outcomes.emplace_back();
    o.id = sqlite3_column_int64(s.stmt, 0);
    o.status = StatusFromString(s.ColumnText(1));
    o.objective = sqlite3_column_double(s.stmt, 2);
    o.objectives = ColumnDoubles(s, 3);
    o.constraints = ColumnDoubles(s, 4);
    o.equalities = ColumnDoubles(s, 5);
    o.recorded_at = sqlite3_column_double(s.stmt, 6);
  }
  return outcomes;
}

}  // namespace railopt::runner
