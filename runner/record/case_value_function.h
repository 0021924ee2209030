// The SQL function railopt_value(blob, i): element i of a case's packed list of
// little-endian doubles (case_blob.h), REAL; NULL for NaN (an absent metric), a
// NULL blob or an index past its end. Included by case_blob.cc (railopt's own
// connections, sqlite3.h) and by sqlite_extension.cc (the loadable extension
// for other programs, sqlite3ext.h, whose macros route the same calls through
// the loader's table): one text, file-local in each.
#pragma once

#include <cmath>
#include <cstddef>

namespace railopt::runner::recorder_detail {
namespace {

void RailoptValueFunction(sqlite3_context* context, int, sqlite3_value** arguments) {
  if (sqlite3_value_type(arguments[0]) == SQLITE_NULL) return sqlite3_result_null(context);
  if (sqlite3_value_type(arguments[0]) != SQLITE_BLOB) {
    return sqlite3_result_error(context, "railopt_value: the first argument is not a blob", -1);
  }
  const void* data = sqlite3_value_blob(arguments[0]);
  const auto bytes = static_cast<std::size_t>(sqlite3_value_bytes(arguments[0]));
  const sqlite3_int64 index = sqlite3_value_int64(arguments[1]);
  if (index < 0 || static_cast<std::size_t>(index) >= bytes / 8)
    return sqlite3_result_null(context);
  const double value = DoubleInBlob(data, static_cast<std::size_t>(index));
  if (std::isnan(value)) return sqlite3_result_null(context);  // an absent metric
  sqlite3_result_double(context, value);
}

}  // namespace
}  // namespace railopt::runner::recorder_detail
