#include <railopt/track/track_psd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::track {
namespace {

using units::kPi;
constexpr double kInPerFt = 12.0;

// The FRA class parameters in the units they are usually quoted in (rad/ft,
// in^2-rad/ft). Class 6 equals section 3.4a of the thesis (A = 0.00159,
// Omega_s = 0.1335, Omega_c = 2 pi / 25 = 0.2513). Classes 1-5 follow the
// FRA-derived table (docs/track.md gives the source and the metric values).
struct ClassRow {
  double a_v, a_a, omega_s, omega_c;  // in^2-rad/ft, in^2-rad/ft, rad/ft, rad/ft
};
// Metric source values (cm^2-rad/m, rad/m), converted below:
//   class: A_v      A_a      Omega_s  Omega_c
//   1      1.2107   3.3634   0.6046   0.8245
//   2      1.0181   1.2107   0.9308   0.8245
//   3      0.6816   0.4128   0.8520   0.8245
//   4      0.5376   0.3027   1.1312   0.8245
//   5      0.2095   0.0762   0.8209   0.8245
//   6      0.0339   0.0339   0.4380   0.8245
constexpr double kMetricTable[6][4] = {
    {1.2107, 3.3634, 0.6046, 0.8245}, {1.0181, 1.2107, 0.9308, 0.8245},
    {0.6816, 0.4128, 0.8520, 0.8245}, {0.5376, 0.3027, 1.1312, 0.8245},
    {0.2095, 0.0762, 0.8209, 0.8245}, {0.0339, 0.0339, 0.4380, 0.8245}};

std::string Trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(Trim(cell));
  return cells;
}

// The columns a track PSD table's header names (-1: absent).
struct TableColumns {
  int omega = -1, lambda = -1, alignment = -1, crosslevel = -1;
  size_t count = 0;
};

TableColumns ParseHeader(const std::vector<std::string>& cells, const std::string& path,
                         int line_no) {
  TableColumns columns;
  columns.count = cells.size();
  for (size_t c = 0; c < cells.size(); ++c) {
    const int ci = static_cast<int>(c);
    if (cells[c] == "wavenumber_rad_per_ft")
      columns.omega = ci;
    else if (cells[c] == "wavelength_ft")
      columns.lambda = ci;
    else if (cells[c] == "alignment_in2_per_rad_per_ft")
      columns.alignment = ci;
    else if (cells[c] == "crosslevel_in2_per_rad_per_ft")
      columns.crosslevel = ci;
  }
  if ((columns.omega < 0 && columns.lambda < 0) || columns.alignment < 0 ||
      columns.crosslevel < 0) {
    throw UserError(SourceLocation{path, line_no}, "track.file",
                    "header must name wavenumber_rad_per_ft (or wavelength_ft), "
                    "alignment_in2_per_rad_per_ft and crosslevel_in2_per_rad_per_ft");
  }
  return columns;
}

// One data row in internal units: rad/in, in^2/(rad/in).
struct TableRow {
  double omega, alignment, crosslevel;
};

TabulatedSpatialPsd FromRows(std::vector<TableRow> rows, const std::string& path) {
  // Wavelength tables run the other way; accept either monotone order.
  if (rows.front().omega > rows.back().omega) std::reverse(rows.begin(), rows.end());
  std::vector<double> o, a, c;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0 && !(rows[i].omega > rows[i - 1].omega)) {
      throw UserError(
          SourceLocation{path, 0}, "track.file",
          "wavenumbers must be strictly monotone (data row " + std::to_string(i + 1) + ")");
    }
    o.push_back(rows[i].omega);
    a.push_back(rows[i].alignment);
    c.push_back(rows[i].crosslevel);
  }
  return TabulatedSpatialPsd(std::move(o), std::move(a), std::move(c));
}

}  // namespace

AnalyticTrackParameters FraClass(int track_class) {
  if (track_class < 1 || track_class > 6) {
    throw UserError(SourceLocation{}, "track.class",
                    "FRA track class must be 1..6, got " + std::to_string(track_class));
  }
  if (track_class == 6) {
    // Section 3.4a, exactly as printed (in^2-rad/ft, rad/ft).
    return {0.00159 / kInPerFt, 0.00159 / kInPerFt, 2.0 * kPi / 25.0 / kInPerFt, 0.1335 / kInPerFt};
  }
  const double* row = kMetricTable[track_class - 1];
  // cm^2-rad/m -> in^2-rad/in: cm^2 = 1/6.4516 in^2; rad/m = 0.0254 rad/in.
  const double area = 1.0 / 6.4516;
  const double per_m = 0.0254;
  AnalyticTrackParameters p;
  p.roughness_crosslevel = row[0] * area * per_m;
  p.roughness_alignment = row[1] * area * per_m;
  p.break_wavenumber_s = row[2] * per_m;
  p.break_wavenumber_c = row[3] * per_m;
  return p;
}

double AlignmentPsd(const AnalyticTrackParameters& p, double omega) {
  const double oc2 = p.break_wavenumber_c * p.break_wavenumber_c;
  const double o2 = omega * omega;
  return p.roughness_alignment * oc2 / (o2 * (o2 + oc2));  // eq 3.4.6
}

double CrosslevelPsd(const AnalyticTrackParameters& p, double omega) {
  const double oc2 = p.break_wavenumber_c * p.break_wavenumber_c;
  const double os2 = p.break_wavenumber_s * p.break_wavenumber_s;
  const double o2 = omega * omega;
  // eq 3.4.7; the factor 4 is needed to reproduce the passive table (docs/track.md).
  return 4.0 * p.roughness_crosslevel * oc2 / ((o2 + oc2) * (o2 + os2));
}

TabulatedSpatialPsd::TabulatedSpatialPsd(std::vector<double> omega, std::vector<double> alignment,
                                         std::vector<double> crosslevel)
    : omega_(std::move(omega)) {
  RAILOPT_CHECK(
      omega_.size() >= 2 && alignment.size() == omega_.size() && crosslevel.size() == omega_.size(),
      "tabulated PSD needs >= 2 rows of equal length");
  for (size_t i = 0; i < omega_.size(); ++i) {
    RAILOPT_CHECK(omega_[i] > 0.0 && alignment[i] > 0.0 && crosslevel[i] > 0.0,
                  "tabulated PSD values must be positive");
    if (i > 0) RAILOPT_CHECK(omega_[i] > omega_[i - 1], "wavenumbers must increase");
    log_omega_.push_back(std::log(omega_[i]));
    log_alignment_.push_back(std::log(alignment[i]));
    log_crosslevel_.push_back(std::log(crosslevel[i]));
  }
}

TabulatedSpatialPsd TabulatedSpatialPsd::FromCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(SourceLocation{path, 0}, "track.file", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsv(text.str(), path);
}

TabulatedSpatialPsd TabulatedSpatialPsd::ParseCsv(std::string_view text, const std::string& path) {
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  std::optional<TableColumns> columns;
  std::vector<TableRow> rows;
  while (std::getline(in, line)) {
    ++line_no;
    std::string t = Trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> cells = SplitCsv(t);
    if (!columns) {
      columns = ParseHeader(cells, path, line_no);
      continue;
    }
    if (cells.size() != columns->count) {
      throw UserError(SourceLocation{path, line_no}, "track.file",
                      "expected " + std::to_string(columns->count) + " columns, found " +
                          std::to_string(cells.size()));
    }
    // A positive finite cell, in internal units. The table takes logarithms,
    // so a value that converts to zero or infinity (a subnormal wavenumber, a
    // PSD near the largest double) is out of range, not a table entry.
    auto cell = [&](int c, const char* name, auto to_internal) {
      const std::string& s = cells[static_cast<size_t>(c)];
      char* end = nullptr;
      double v = std::strtod(s.c_str(), &end);
      const auto where = [&] {
        return std::string("column ") + std::to_string(c + 1) + " (" + name + "): ";
      };
      if (s.empty() || end == nullptr || *end != '\0' || !std::isfinite(v) || v <= 0.0) {
        throw UserError(SourceLocation{path, line_no}, "track.file",
                        where() + "expected a positive finite number, found '" + s + "'");
      }
      const double internal = to_internal(v);
      if (!std::isfinite(internal) || internal <= 0.0) {
        throw UserError(SourceLocation{path, line_no}, "track.file",
                        where() + "'" + s + "' is out of range (it converts to " +
                            std::to_string(internal) + " in rad/in or in^2/(rad/in))");
      }
      return internal;
    };
    const auto psd_internal = [](double per_rad_per_ft) { return per_rad_per_ft * kInPerFt; };
    const double omega =
        columns->omega >= 0
            ? cell(columns->omega, "wavenumber_rad_per_ft", [](double v) { return v / kInPerFt; })
            : cell(columns->lambda, "wavelength_ft",
                   [](double v) { return 2.0 * kPi / v / kInPerFt; });
    const double al = cell(columns->alignment, "alignment_in2_per_rad_per_ft", psd_internal);
    const double cr = cell(columns->crosslevel, "crosslevel_in2_per_rad_per_ft", psd_internal);
    rows.push_back({omega, al, cr});
  }
  if (rows.size() < 2) {
    throw UserError(SourceLocation{path, line_no}, "track.file", "needs at least 2 data rows");
  }
  return FromRows(std::move(rows), path);
}

double TabulatedSpatialPsd::Interpolate(const std::vector<double>& lx,
                                        const std::vector<double>& ly, double omega) {
  const double x = std::log(omega);
  size_t i = 1;
  while (i + 1 < lx.size() && x > lx[i]) ++i;  // segment [i-1, i]; end segments extrapolate
  const double t = (x - lx[i - 1]) / (lx[i] - lx[i - 1]);
  return std::exp(ly[i - 1] + t * (ly[i] - ly[i - 1]));
}

double TabulatedSpatialPsd::Alignment(double omega) const {
  return Interpolate(log_omega_, log_alignment_, omega);
}
double TabulatedSpatialPsd::Crosslevel(double omega) const {
  return Interpolate(log_omega_, log_crosslevel_, omega);
}

TrackInput::TrackInput(AnalyticTrackParameters analytic, double scale)
    : tabulated_(false), analytic_(analytic), scale_(scale) {}
TrackInput::TrackInput(TabulatedSpatialPsd table, double scale) : tabulated_(true), scale_(scale) {
  table_.push_back(std::move(table));
}

void TrackInput::TemporalPsd(double f, double v, double* alignment, double* crosslevel) const {
  const double omega = WavenumberAt(f, v);
  double sa, sc;
  if (tabulated_) {
    sa = table_.front().Alignment(omega);
    sc = table_.front().Crosslevel(omega);
  } else {
    sa = AlignmentPsd(analytic_, omega);
    sc = CrosslevelPsd(analytic_, omega);
  }
  const double patch = ContactPatchGain(omega);
  *alignment = scale_ * patch * TemporalPsdPerHz(sa, v);
  *crosslevel = scale_ * patch * TemporalPsdPerHz(sc, v);
}

double TrackInput::ContactPatchGain(double omega) const {
  if (!(min_wavelength_in_ > 0.0)) return 1.0;
  const double r = omega * min_wavelength_in_ / 6.283185307179586;  // Omega / Omega_c
  return 1.0 / (1.0 + r * r * r * r);
}

}  // namespace railopt::track
