#include <railopt/signal/contact_geometry.h>

#include <algorithm>
#include <cmath>

#include <railopt/core/error.h>
#include <railopt/core/format.h>
#include <railopt/signal/csv.h>

namespace railopt::signal {
namespace {

ProfileShape ParseShape(std::string_view text, const std::string& file, const char* quantity) {
  const CsvTable table = ParseCsvTable(text, file);
  std::string error;
  auto column = [&](size_t c, const char* wanted) {
    if (c >= table.header.size())
      throw CsvError(file, table.header_line, static_cast<int>(c + 1), "",
                     std::string("missing column '") + wanted + "_in'");
    const auto name = SplitColumnName(table.header[c], &error);
    if (!name || name->quantity != wanted ||
        !(name->parsed.dimension == units::Dimension{1, 0, 0, 0}))
      throw CsvError(
          file, table.header_line, static_cast<int>(c + 1), table.header[c],
          std::string("expected '") + wanted + "_<length unit>', e.g. '" + wanted + "_in'");
    return name->parsed.factor;  // to inches
  };
  const double lateral = column(0, "lateral"), value = column(1, quantity);
  if (table.rows() < 3)
    throw CsvError(file, table.header_line, 0, "",
                   "too short: " + std::to_string(table.rows()) + " points, at least 3 needed");
  ProfileShape shape;
  shape.source = file;
  for (size_t r = 0; r < table.rows(); ++r) {
    shape.lateral_in.push_back(table.columns[0][r] * lateral);
    shape.value_in.push_back(table.columns[1][r] * value);
    if (r > 0 && !(shape.lateral_in[r] > shape.lateral_in[r - 1]))
      throw CsvError(file, table.lines[r], 1, table.header[0],
                     "lateral position not increasing: " + FormatNumber(table.columns[0][r]));
  }
  return shape;
}

// Linear interpolation of the shape at s; false outside its lateral range.
bool ValueAt(const ProfileShape& shape, double s, double* value) {
  const std::vector<double>& x = shape.lateral_in;
  if (s < x.front() || s > x.back()) return false;
  const size_t i = std::clamp<size_t>(
      static_cast<size_t>(std::upper_bound(x.begin(), x.end(), s) - x.begin()), 1, x.size() - 1);
  const double u = (s - x[i - 1]) / (x[i] - x[i - 1]);
  *value = shape.value_in[i - 1] + u * (shape.value_in[i] - shape.value_in[i - 1]);
  return true;
}

// Rolling radius and contact angle of one wheel shifted by y toward its rail.
bool Contact(const ProfileShape& wheel, const ProfileShape& rail, double y, double* radius,
             double* angle) {
  double best = -1e300;
  size_t at = 0;
  for (size_t k = 0; k < rail.lateral_in.size(); ++k) {
    double r = 0.0;
    if (!ValueAt(wheel, rail.lateral_in[k] - y, &r)) continue;
    if (r + rail.value_in[k] > best) {
      best = r + rail.value_in[k];
      at = k;
      *radius = r;
    }
  }
  if (best == -1e300) return false;
  const size_t lo = at == 0 ? 0 : at - 1, hi = at + 1 < rail.lateral_in.size() ? at + 1 : at;
  const double slope =
      (rail.value_in[hi] - rail.value_in[lo]) / (rail.lateral_in[hi] - rail.lateral_in[lo]);
  *angle = std::atan(slope);
  return true;
}

}  // namespace

ProfileShape ParseWheelShapeCsv(std::string_view text, const std::string& file) {
  return ParseShape(text, file, "radius");
}
ProfileShape ParseRailShapeCsv(std::string_view text, const std::string& file) {
  return ParseShape(text, file, "height");
}
ProfileShape ReadWheelShapeCsv(const std::string& path) {
  return ParseWheelShapeCsv(ReadTextFile(path), path);
}
ProfileShape ReadRailShapeCsv(const std::string& path) {
  return ParseRailShapeCsv(ReadTextFile(path), path);
}

WheelRailProfile ContactTable(const ProfileShape& wheel, const ProfileShape& rail,
                              double max_shift_in, double step_in) {
  RAILOPT_CHECK(max_shift_in > 0.0 && step_in > 0.0, "contact table: shifts > 0");
  WheelRailProfile table;
  table.source = wheel.source;
  const long steps = std::lround(max_shift_in / step_in);
  for (long i = -steps; i <= steps; ++i) {
    const double y = static_cast<double>(i) * step_in;
    double r_left = 0.0, r_right = 0.0, a_left = 0.0, a_right = 0.0;
    if (!Contact(wheel, rail, y, &r_left, &a_left) || !Contact(wheel, rail, -y, &r_right, &a_right))
      throw UserError(SourceLocation{wheel.source, 0}, "",
                      "at a shift of " + FormatNumber(y) + " in the wheel (" + wheel.source +
                          ") and rail (" + rail.source + ") shapes do not overlap");
    table.wheelset_displacement_in.push_back(y);
    table.rolling_radius_difference_in.push_back(r_left - r_right);
    table.contact_angle_difference_rad.push_back(a_left - a_right);
    table.lines.push_back(0);
  }
  return table;
}

}  // namespace railopt::signal
