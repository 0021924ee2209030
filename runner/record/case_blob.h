// The numbers of a case in the case database (schema version 3): each list of
// doubles (point, inputs, metrics, objectives, constraints, equalities) is one
// blob of little-endian IEEE 754 float64, 8 bytes a value, in the order of the
// case's name list; NaN is an absent metric. Also the text form of schema
// version 2 (a JSON array, `null` for a non-finite value), read by the
// migration and by readers of old databases, and the SQL functions the view
// case_values and the migration use (railopt_value, railopt_pack). Internal to
// runner/.
#pragma once

#include <sqlite3.h>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace railopt::runner::recorder_detail {

// `count` values appended to *out as 8 little-endian bytes each.
void AppendDoubles(std::string* out, const double* values, std::size_t count);
// The values of a blob of `bytes` bytes (a multiple of 8; the caller checks).
std::vector<double> DoublesFromBlob(const void* data, std::size_t bytes);
// Value `index` of a blob of `bytes` bytes (index < bytes / 8).
inline double DoubleInBlob(const void* data, std::size_t index) {
  const auto* bytes = static_cast<const unsigned char*>(data) + 8 * index;
  if constexpr (std::endian::native == std::endian::little) {
    double value;
    std::memcpy(&value, bytes, 8);
    return value;
  } else {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= static_cast<std::uint64_t>(bytes[b]) << (8 * b);
    return std::bit_cast<double>(bits);
  }
}

// The numbers of a JSON array as schema version 2 wrote them (`null`: NaN),
// into *out; false if `text` is not such an array.
bool ParseJsonNumbers(std::string_view text, std::vector<double>* out);

// Registers on `db`:
//   railopt_value(BLOB, i)  value i of a blob (REAL); NULL for NaN (an absent
//                           metric), a NULL blob, or an index past its end;
//   railopt_pack(TEXT)      a schema-2 JSON array of numbers as a blob (NULL
//                           stays NULL; anything else is an SQL error).
// Both deterministic and innocuous: usable in views and by any schema.
void RegisterCaseFunctions(sqlite3* db);

}  // namespace railopt::runner::recorder_detail
