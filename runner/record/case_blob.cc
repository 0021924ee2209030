#include "case_blob.h"

#include "case_value_function.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace railopt::runner::recorder_detail {

void AppendDoubles(std::string* out, const double* values, std::size_t count) {
  const std::size_t start = out->size();
  out->resize(start + 8 * count);
  char* bytes = out->data() + start;
  if constexpr (std::endian::native == std::endian::little) {
    if (count > 0) std::memcpy(bytes, values, 8 * count);
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const auto bits = std::bit_cast<std::uint64_t>(values[i]);
      for (int b = 0; b < 8; ++b) bytes[8 * i + b] = static_cast<char>(bits >> (8 * b));
    }
  }
}

std::vector<double> DoublesFromBlob(const void* data, std::size_t bytes) {
  std::vector<double> values(bytes / 8);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = DoubleInBlob(data, i);
  return values;
}

bool ParseJsonNumbers(std::string_view text, std::vector<double>* out) {
  out->clear();
  const char* at = text.data();
  const char* end = at + text.size();
  auto skip_blanks = [&] {
    while (at < end && (*at == ' ' || *at == '\t' || *at == '\n' || *at == '\r')) ++at;
  };
  skip_blanks();
  if (at == end || *at++ != '[') return false;
  skip_blanks();
  if (at < end && *at == ']') {
    ++at;
    skip_blanks();
    return at == end;
  }
  while (at < end) {
    skip_blanks();
    double value = std::numeric_limits<double>::quiet_NaN();
    if (end - at >= 4 && std::memcmp(at, "null", 4) == 0) {
      at += 4;
    } else {
      const auto parsed = std::from_chars(at, end, value);
      if (parsed.ec != std::errc() || parsed.ptr == at) return false;
      at = parsed.ptr;
    }
    out->push_back(value);
    skip_blanks();
    if (at == end) return false;
    const char separator = *at++;
    if (separator == ']') {
      skip_blanks();
      return at == end;
    }
    if (separator != ',') return false;
  }
  return false;
}

namespace {

void PackFunction(sqlite3_context* context, int, sqlite3_value** arguments) {
  if (sqlite3_value_type(arguments[0]) == SQLITE_NULL) return sqlite3_result_null(context);
  const auto* text = reinterpret_cast<const char*>(sqlite3_value_text(arguments[0]));
  const auto size = static_cast<std::size_t>(sqlite3_value_bytes(arguments[0]));
  thread_local std::vector<double> values;
  thread_local std::string blob;
  if (text == nullptr || !ParseJsonNumbers(std::string_view(text, size), &values)) {
    return sqlite3_result_error(context, "a stored list is not a JSON array of numbers", -1);
  }
  blob.clear();
  AppendDoubles(&blob, values.data(), values.size());
  // A zero-length blob, not NULL, for an empty list.
  sqlite3_result_blob(context, blob.empty() ? "" : blob.data(), static_cast<int>(blob.size()),
                      SQLITE_TRANSIENT);
}

}  // namespace

void RegisterCaseFunctions(sqlite3* db) {
  constexpr int kFlags = SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS;
  sqlite3_create_function(db, "railopt_value", 2, kFlags, nullptr, RailoptValueFunction, nullptr,
                          nullptr);
  sqlite3_create_function(db, "railopt_pack", 1, kFlags, nullptr, PackFunction, nullptr, nullptr);
}

}  // namespace railopt::runner::recorder_detail
