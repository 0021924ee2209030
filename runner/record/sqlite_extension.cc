// A loadable SQLite extension with railopt_value (case_value_function.h), so
// that any SQLite program reads a study's `case_values` view, whose columns
// unpack the case blobs with it:
//   sqlite3 -cmd '.load PREFIX/lib/railopt/railopt_sqlite' DIR/cases.sqlite
//   sqlite> SELECT id, rms_front_accel_g FROM case_values LIMIT 5;
// (Python: db.enable_load_extension(True); db.load_extension(PATH)). SQLite
// derives the entry point from the file name: sqlite3_railoptsqlite_init.
#include <sqlite3ext.h>
SQLITE_EXTENSION_INIT1

#include "case_blob.h"
#include "case_value_function.h"

extern "C" int sqlite3_railoptsqlite_init(sqlite3* db, char** /*error*/,
                                          const sqlite3_api_routines* api) {
  SQLITE_EXTENSION_INIT2(api);
  constexpr int kFlags = SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS;
  return sqlite3_create_function(db, "railopt_value", 2, kFlags, nullptr,
                                 railopt::runner::recorder_detail::RailoptValueFunction, nullptr,
                                 nullptr);
}
