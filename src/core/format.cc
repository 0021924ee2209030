#include <railopt/core/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace railopt {

std::string FormatNumber(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", std::clamp(digits, 1, 17), value);
  return buffer;
}

std::string FormatNumber(double value, int digits, std::string_view missing) {
  return std::isfinite(value) ? FormatNumber(value, digits) : std::string(missing);
}

std::string ReportNumber(double value, int digits) { return FormatNumber(value, digits, "n/a"); }

std::string ExactNumber(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace railopt
