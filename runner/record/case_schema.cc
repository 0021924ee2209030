// The cases table, its view case_values, and the migration of a schema-2
// database (numbers as JSON text) to schema 3 (numbers as binary blobs).
#include <map>
#include <set>

#include "case_blob.h"
#include "recorder_sqlite.h"

namespace railopt::runner::recorder_detail {

std::string CasesTableSql(const std::string& table) {
  return "CREATE TABLE " + table +
         "(id INTEGER PRIMARY KEY, point BLOB NOT NULL, input_names INTEGER, inputs BLOB,"
         " status TEXT, reason TEXT, metric_names INTEGER, metrics BLOB, objective REAL,"
         " objectives BLOB, constraints BLOB, equalities BLOB, wall_time_s REAL, thread INTEGER,"
         " recorded_at REAL);";
}

// A name in several lists: a CASE over the list ids. Names equal to a scalar
// column are left out; a name both an input and a metric reads the metric.
std::string CaseValuesViewSql(const NameSets& name_sets) {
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
        expr += " WHEN " + std::to_string(id) + " THEN railopt_value(" + values + ", " +
                std::to_string(index) + ")";
      }
      return expr + " END";
    };
    sql += ", coalesce(" + pick("metric_names", "metrics") + ", " + pick("input_names", "inputs") +
           ") AS " + QuotedIdentifier(name);
  }
  return sql + " FROM cases;";
}

// One transaction: a database killed during it is the schema-2 database it
// was (SQLite's journal), never half of each. The table is built anew rather
// than updated in place, so that its columns are declared BLOB and its rows
// packed. The old table's pages, free after it, would keep the file at the
// old size plus the new table's (271 MB for 186 000 vehicle cases that take
// 105 MB): a VACUUM gives them back, best effort (SQLite may need free disk
// up to twice the database's size; without it the database is as correct,
// only larger).
void MigrateToBinary(sqlite3* db, const std::string& path, const NameSets& sets) {
  try {
    Exec(db, path, "BEGIN IMMEDIATE");
    Exec(db, path,
         "DROP VIEW IF EXISTS case_values;" + CasesTableSql("cases_binary") +
             "INSERT INTO cases_binary(id, point, input_names, inputs, status, reason,"
             " metric_names, metrics, objective, objectives, constraints, equalities,"
             " wall_time_s, thread, recorded_at)"
             " SELECT id, railopt_pack(point), input_names, railopt_pack(inputs), status, reason,"
             " metric_names, railopt_pack(metrics), objective, railopt_pack(objectives),"
             " railopt_pack(constraints), railopt_pack(equalities), wall_time_s, thread,"
             " recorded_at FROM cases ORDER BY id;"
             "DROP TABLE cases; ALTER TABLE cases_binary RENAME TO cases;" +
             CaseValuesViewSql(sets) + "UPDATE railopt_meta SET value = '" +
             std::to_string(kSchemaVersion) + "' WHERE key = 'schema_version';");
    Exec(db, path, "COMMIT");
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  sqlite3_exec(db, "VACUUM", nullptr, nullptr, nullptr);
}

}  // namespace railopt::runner::recorder_detail
