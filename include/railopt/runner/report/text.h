// The text of the report page: escaping, numbers, metric names and their units.
#pragma once

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace railopt::runner::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Text for an HTML text node or attribute.
std::string Esc(const std::string& text);
// `digits` significant digits; "–" for a non-finite value.
std::string Fmt(double value, int digits = 4);
// A JSON value of a summary as a table cell.
std::string JsonText(const nlohmann::json& v);
// The whole file ("" when it cannot be read).
std::string ReadText(const std::filesystem::path& path);

struct NamePart {
  std::string label;
  std::string unit;
};
// Metric and column names end in their unit (docs/cli.md); this turns
// "rms_front_accel_g" into {"rms front accel", "g"}.
NamePart SplitUnit(const std::string& name);
// "rms front accel (g)".
std::string MetricLabel(const std::string& name);
// "rms front accel".
std::string ShortLabel(const std::string& metric);
// "rms front accel (g)" -> "rms front accel": an axis label as a title.
std::string WithoutUnit(const std::string& label);

}  // namespace railopt::runner::report
