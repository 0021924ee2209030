#include <railopt/signal/profile.h>

#include <cmath>
#include <optional>

#include <railopt/core/format.h>
#include <railopt/core/units.h>
#include <railopt/signal/csv.h>

namespace railopt::signal {
namespace {

constexpr units::Dimension kLength{1, 0, 0, 0};
constexpr units::Dimension kNone{0, 0, 0, 0};

// Factor of an angle column to rad (rad, or deg through ParseColumnUnit).
std::optional<double> AngleFactor(const ColumnName& column) {
  if (column.parsed.dimension == kNone) return column.parsed.factor;
  return std::nullopt;
}

struct Columns {
  int displacement = -1;
  int radius_left = -1;
  int radius_right = -1;
  int radius_difference = -1;
  int angle_left = -1;
  int angle_right = -1;
  int angle_difference = -1;
};

LinearizationFit Fit(const WheelRailProfile& profile, const std::vector<double>& difference,
                     const TreadRange& range, double scale, const char* what) {
  std::string error;
  if (!range.IsValid(&error)) throw UserError(SourceLocation{profile.source, 0}, "", error);
  std::vector<double> y;
  std::vector<double> d;
  for (size_t i = 0; i < profile.wheelset_displacement_in.size(); ++i) {
    const double yi = profile.wheelset_displacement_in[i];
    if (yi >= range.lower_in && yi <= range.upper_in) {
      y.push_back(yi);
      d.push_back(difference[i]);
    }
  }
  const size_t n = y.size();
  const size_t needed = range.fit_intercept ? 3 : 2;
  if (n < needed) {
    throw UserError(SourceLocation{profile.source, 0}, "",
                    std::string(what) + ": " + std::to_string(n) + " profile point(s) in the " +
                        "tread range [" + FormatNumber(range.lower_in) + ", " +
                        FormatNumber(range.upper_in) + "] in, at least " + std::to_string(needed) +
                        " needed");
  }
  double y_mean = 0.0;
  double d_mean = 0.0;
  if (range.fit_intercept) {
    for (size_t i = 0; i < n; ++i) {
      y_mean += y[i];
      d_mean += d[i];
    }
    y_mean /= static_cast<double>(n);
    d_mean /= static_cast<double>(n);
  }
  double sxx = 0.0;
  double sxy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sxx += (y[i] - y_mean) * (y[i] - y_mean);
    sxy += (y[i] - y_mean) * (d[i] - d_mean);
  }
  if (!(sxx > 0.0)) {
    throw UserError(SourceLocation{profile.source, 0}, "",
                    std::string(what) + ": the profile points in the tread range do not span " +
                        "a displacement");
  }
  const double slope = sxy / sxx;
  const double intercept = d_mean - slope * y_mean;
  double sse = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double r = d[i] - intercept - slope * y[i];
    sse += r * r;
  }
  const double dof = static_cast<double>(n - needed + 1);  // n - number of fitted terms
  LinearizationFit fit;
  fit.points = static_cast<int>(n);
  fit.value = 0.5 * scale * slope;  // eq 2.3.1 / 2.3.2: the slope of the difference is 2x
  fit.std_error = 0.5 * std::abs(scale) * std::sqrt(sse / dof / sxx);
  fit.intercept = intercept;
  fit.residual_rms = std::sqrt(sse / static_cast<double>(n));
  // The thesis' figure: pointwise eq 2.3.1 at the two ends of the tread, averaged.
  double sum = 0.0;
  int count = 0;
  for (size_t i : {size_t{0}, n - 1}) {
    if (y[i] != 0.0) {
      sum += 0.5 * scale * d[i] / y[i];
      ++count;
    }
  }
  fit.two_extremes = count > 0 ? sum / count : 0.0;
  return fit;
}

}  // namespace

namespace {

// Where each profile quantity goes, and whether its unit is an angle's.
struct QuantitySlot {
  const char* quantity;
  int Columns::*slot;
  bool angle;
};
constexpr QuantitySlot kQuantities[] = {
    {"wheelset_displacement", &Columns::displacement, false},
    {"rolling_radius_left", &Columns::radius_left, false},
    {"rolling_radius_right", &Columns::radius_right, false},
    {"rolling_radius_difference", &Columns::radius_difference, false},
    {"contact_angle_left", &Columns::angle_left, true},
    {"contact_angle_right", &Columns::angle_right, true},
    {"contact_angle_difference", &Columns::angle_difference, true}};

// The column of each quantity in the header, with its parsed name and unit.
Columns AssignColumns(const CsvTable& table, const std::string& file,
                      std::vector<ColumnName>* names) {
  const int header_line = table.header_line;
  Columns columns;
  for (size_t c = 0; c < table.header.size(); ++c) {
    const int index = static_cast<int>(c);
    std::string error;
    const std::optional<ColumnName> name = SplitColumnName(table.header[c], &error);
    if (!name) throw CsvError(file, header_line, index + 1, table.header[c], error);
    names->push_back(*name);
    const QuantitySlot* known = nullptr;
    for (const auto& q : kQuantities) {
      if (name->quantity == q.quantity) known = &q;
    }
    if (known == nullptr) {
      throw CsvError(file, header_line, index + 1, table.header[c],
                     "unknown profile column; expected wheelset_displacement_<unit>, "
                     "rolling_radius_left/right/difference_<unit>, "
                     "contact_angle_left/right/difference_<rad|deg>");
    }
    int& slot = columns.*(known->slot);
    if (slot >= 0) {
      throw CsvError(file, header_line, index + 1, table.header[c],
                     "'" + name->quantity + "' also in column " + std::to_string(slot + 1));
    }
    if (known->angle ? !AngleFactor(*name) : !(name->parsed.dimension == kLength)) {
      throw CsvError(file, header_line, index + 1, table.header[c],
                     "wrong units: '" + name->unit + "' is not " +
                         (known->angle ? "an angle unit (rad or deg)" : "a length unit"));
    }
    slot = index;
  }
  if (columns.displacement != 0) {
    throw CsvError(file, header_line, 1, table.header[0],
                   "the first column must be the wheelset displacement, e.g. "
                   "'wheelset_displacement_in'");
  }
  return columns;
}

// One rolling-radius description (a left/right pair or the difference) and at
// most one contact-angle description.
void CheckColumnSet(const Columns& columns, const std::string& file, int header_line) {
  const bool pair = columns.radius_left >= 0 || columns.radius_right >= 0;
  if (pair && (columns.radius_left < 0 || columns.radius_right < 0)) {
    throw CsvError(file, header_line, 0, "",
                   "rolling_radius_left and rolling_radius_right must be given together");
  }
  if (pair == (columns.radius_difference >= 0)) {
    throw CsvError(file, header_line, 0, "",
                   pair ? "give either rolling_radius_left/right or rolling_radius_difference, "
                          "not both"
                        : "no rolling radius: give rolling_radius_left_<unit> and "
                          "rolling_radius_right_<unit>, or rolling_radius_difference_<unit>");
  }
  const bool angle_pair = columns.angle_left >= 0 || columns.angle_right >= 0;
  if (angle_pair && (columns.angle_left < 0 || columns.angle_right < 0)) {
    throw CsvError(file, header_line, 0, "",
                   "contact_angle_left and contact_angle_right must be given together");
  }
  if (angle_pair && columns.angle_difference >= 0) {
    throw CsvError(file, header_line, 0, "",
                   "give either contact_angle_left/right or contact_angle_difference, not both");
  }
}

}  // namespace

bool TreadRange::IsValid(std::string* error) const {
  if (!(std::isfinite(lower_in) && std::isfinite(upper_in) && lower_in < upper_in)) {
    if (error) *error = "tread range must have finite lower_in < upper_in";
    return false;
  }
  return true;
}

WheelRailProfile ParseProfileCsv(std::string_view text, const std::string& file) {
  const CsvTable table = ParseCsvTable(text, file);
  const int header_line = table.header_line;
  std::vector<ColumnName> names;
  const Columns columns = AssignColumns(table, file, &names);
  CheckColumnSet(columns, file, header_line);
  const bool pair = columns.radius_left >= 0;
  const bool angle_pair = columns.angle_left >= 0;
  const size_t n = table.rows();
  if (n < 2) {
    throw CsvError(file, n == 0 ? header_line : table.lines.back(), 0, "",
                   "too short: " + std::to_string(n) + " profile points, at least 2 needed");
  }
  auto values = [&](int column, double factor) {
    std::vector<double> v = table.columns[static_cast<size_t>(column)];
    for (double& x : v) x *= factor;
    return v;
  };
  auto length_factor = [&](int column) {
    return names[static_cast<size_t>(column)].parsed.factor;  // to inches
  };
  auto angle_factor = [&](int column) { return *AngleFactor(names[static_cast<size_t>(column)]); };

  WheelRailProfile profile;
  profile.source = file;
  profile.lines = table.lines;
  profile.wheelset_displacement_in = values(0, length_factor(0));
  for (size_t r = 1; r < n; ++r) {
    if (!(profile.wheelset_displacement_in[r] > profile.wheelset_displacement_in[r - 1])) {
      throw CsvError(file, table.lines[r], 1, table.header[0],
                     "wheelset displacement not increasing: " + FormatNumber(table.columns[0][r]) +
                         " after " + FormatNumber(table.columns[0][r - 1]) + " on line " +
                         std::to_string(table.lines[r - 1]));
    }
  }
  if (pair) {
    const std::vector<double> left =
        values(columns.radius_left, length_factor(columns.radius_left));
    const std::vector<double> right =
        values(columns.radius_right, length_factor(columns.radius_right));
    profile.rolling_radius_difference_in.resize(n);
    for (size_t r = 0; r < n; ++r) profile.rolling_radius_difference_in[r] = left[r] - right[r];
  } else {
    profile.rolling_radius_difference_in =
        values(columns.radius_difference, length_factor(columns.radius_difference));
  }
  if (angle_pair) {
    const std::vector<double> left = values(columns.angle_left, angle_factor(columns.angle_left));
    const std::vector<double> right =
        values(columns.angle_right, angle_factor(columns.angle_right));
    profile.contact_angle_difference_rad.resize(n);
    for (size_t r = 0; r < n; ++r) profile.contact_angle_difference_rad[r] = left[r] - right[r];
  } else if (columns.angle_difference >= 0) {
    profile.contact_angle_difference_rad =
        values(columns.angle_difference, angle_factor(columns.angle_difference));
  }
  return profile;
}

WheelRailProfile ReadProfileCsv(const std::string& path) {
  return ParseProfileCsv(ReadTextFile(path), path);
}

LinearizationFit EffectiveConicity(const WheelRailProfile& profile, const TreadRange& range) {
  return Fit(profile, profile.rolling_radius_difference_in, range, 1.0, "conicity (eq 2.3.1)");
}

LinearizationFit ContactAngleConstant(const WheelRailProfile& profile, double half_gauge_in,
                                      const TreadRange& range) {
  if (!(half_gauge_in > 0.0 && std::isfinite(half_gauge_in))) {
    throw UserError(SourceLocation{profile.source, 0}, "",
                    "half gauge a must be > 0 in, got " + FormatNumber(half_gauge_in));
  }
  if (profile.contact_angle_difference_rad.empty()) {
    throw UserError(SourceLocation{profile.source, 0}, "",
                    "contact-angle constant (eq 2.3.2): the profile has no contact_angle "
                    "columns");
  }
  return Fit(profile, profile.contact_angle_difference_rad, range, half_gauge_in,
             "contact-angle constant (eq 2.3.2)");
}

}  // namespace railopt::signal
