#include <railopt/signal/csv.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

namespace railopt::signal {
namespace {

std::string Compose(int column, const std::string& column_name, const std::string& message) {
  if (column <= 0) return message;
  return "column " + std::to_string(column) + " '" + column_name + "': " + message;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(Trim(line.substr(start)));
      return cells;
    }
    cells.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

// Column names are lower snake_case ("frequency_hz", "power_kw"), while units.h
// spells some atoms with capitals (Hz, kW, N, Pa, degR, K). A unit that does not
// parse as written is retried with these lower-case atoms mapped to their spelling.
std::string CanonicalUnitSpelling(std::string_view unit) {
  static const std::map<std::string, std::string, std::less<>> kAliases = {
      {"hz", "Hz"},   {"n", "N"}, {"kn", "kN"}, {"pa", "Pa"}, {"kpa", "kPa"},
      {"mpa", "MPa"}, {"w", "W"}, {"kw", "kW"}, {"k", "K"},   {"degr", "degR"},
  };
  std::string out;
  size_t i = 0;
  while (i < unit.size()) {
    const char c = unit[i];
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
    if (!alpha) {
      out += c;
      ++i;
      continue;
    }
    size_t j = i;
    while (j < unit.size() &&
           ((unit[j] >= 'a' && unit[j] <= 'z') || (unit[j] >= 'A' && unit[j] <= 'Z'))) {
      ++j;
    }
    const std::string_view atom = unit.substr(i, j - i);
    const auto alias = kAliases.find(Lower(atom));
    out += alias != kAliases.end() ? alias->second : std::string(atom);
    i = j;
  }
  return out;
}

}  // namespace

std::optional<units::Unit> ParseColumnUnit(std::string_view unit, std::string* error) {
  std::string first_error;
  if (std::optional<units::Unit> parsed = units::Parse(unit, &first_error)) return parsed;
  const std::string canonical = CanonicalUnitSpelling(unit);
  if (canonical != unit) {
    if (std::optional<units::Unit> parsed = units::Parse(canonical, nullptr)) return parsed;
  }
  // Degrees, which units.h lacks: "deg" as the first atom, to the first power
  // ("deg", "deg/s", "deg/s^2"), is pi/180 rad.
  if (unit.size() >= 3 && unit.substr(0, 3) == "deg" &&
      (unit.size() == 3 || unit[3] == '/' || unit[3] == '-' || unit[3] == '*')) {
    const std::string as_rad = "rad" + std::string(unit.substr(3));
    if (std::optional<units::Unit> parsed = ParseColumnUnit(as_rad, nullptr)) {
      parsed->factor *= std::numbers::pi / 180.0;
      return parsed;
    }
  }
  if (error) *error = first_error;
  return std::nullopt;
}

CsvError::CsvError(const std::string& file, int line, int column, const std::string& column_name,
                   const std::string& message)
    : UserError(SourceLocation{file, line}, "", Compose(column, column_name, message)),
      column_(column),
      column_name_(column_name) {}

std::optional<ColumnName> SplitColumnName(std::string_view header, std::string* error) {
  const size_t underscore = header.rfind('_');
  if (underscore == std::string_view::npos || underscore == 0 || underscore + 1 == header.size()) {
    if (error) {
      *error = "no unit in column name '" + std::string(header) +
               "': expected '<quantity>_<unit>', e.g. 'front_accel_g' or 'string_pot_in'";
    }
    return std::nullopt;
  }
  ColumnName out;
  out.name = std::string(header);
  out.quantity = std::string(header.substr(0, underscore));
  out.unit = std::string(header.substr(underscore + 1));
  std::string unit_error;
  const std::optional<units::Unit> unit = ParseColumnUnit(out.unit, &unit_error);
  if (!unit) {
    if (error) {
      *error = "unknown unit '" + out.unit + "' in column name '" + out.name +
               "' (the unit is the text after the last '_'): " + unit_error;
    }
    return std::nullopt;
  }
  out.parsed = *unit;
  return out;
}

namespace {

// A comment line: `# key = value` is the table's metadata (a key once); any
// other comment is skipped.
void ReadCommentLine(std::string_view line, const std::string& file, int line_number,
                     CsvTable* table) {
  const std::string_view body = Trim(line.substr(1));
  const size_t equals = body.find('=');
  if (equals == std::string_view::npos) return;
  const std::string key = Lower(Trim(body.substr(0, equals)));
  const std::string value(Trim(body.substr(equals + 1)));
  if (key.empty() || key.find(' ') != std::string::npos) return;
  if (table->metadata.count(key)) {
    throw CsvError(file, line_number, 0, "",
                   "metadata '" + key + "' given twice (first on line " +
                       std::to_string(table->metadata_lines[key]) + ")");
  }
  table->metadata[key] = value;
  table->metadata_lines[key] = line_number;
}

// The header: column names, none empty, none twice.
void ReadHeaderLine(const std::vector<std::string_view>& cells, const std::string& file,
                    int line_number, CsvTable* table) {
  table->header_line = line_number;
  for (size_t c = 0; c < cells.size(); ++c) {
    const std::string name(cells[c]);
    if (name.empty()) {
      throw CsvError(file, line_number, static_cast<int>(c + 1), "",
                     "empty column name in the header");
    }
    for (size_t previous = 0; previous < c; ++previous) {
      if (table->header[previous] == name) {
        throw CsvError(file, line_number, static_cast<int>(c + 1), name,
                       "duplicate column name (also column " + std::to_string(previous + 1) + ")");
      }
    }
    table->header.push_back(name);
  }
  table->columns.assign(table->header.size(), {});
}

// One cell of a data row: a finite number (a leading '+' allowed).
double ReadCell(std::string_view written, const std::string& file, int line_number, int column,
                const std::string& column_name) {
  std::string_view cell = written;
  if (cell.empty()) throw CsvError(file, line_number, column, column_name, "empty cell");
  if (cell.front() == '+') cell.remove_prefix(1);
  double value = 0.0;
  const auto [end_ptr, status] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  if (status != std::errc() || end_ptr != cell.data() + cell.size()) {
    throw CsvError(file, line_number, column, column_name,
                   "'" + std::string(written) + "' is not a number");
  }
  if (std::isnan(value)) throw CsvError(file, line_number, column, column_name, "NaN cell");
  if (!std::isfinite(value)) {
    throw CsvError(file, line_number, column, column_name,
                   "infinite cell '" + std::string(written) + "'");
  }
  return value;
}

// A data row: as many cells as the header has columns.
void ReadDataRow(const std::vector<std::string_view>& cells, const std::string& file,
                 int line_number, CsvTable* table) {
  if (cells.size() != table->header.size()) {
    throw CsvError(file, line_number, 0, "",
                   "ragged row: " + std::to_string(cells.size()) + " cells, the header (line " +
                       std::to_string(table->header_line) + ") has " +
                       std::to_string(table->header.size()));
  }
  for (size_t c = 0; c < cells.size(); ++c) {
    table->columns[c].push_back(
        ReadCell(cells[c], file, line_number, static_cast<int>(c + 1), table->header[c]));
  }
  table->lines.push_back(line_number);
}

}  // namespace

CsvTable ParseCsvTable(std::string_view text, const std::string& file) {
  CsvTable table;
  table.file = file;
  int line_number = 0;
  size_t position = 0;
  bool have_header = false;
  while (position <= text.size()) {
    if (position == text.size()) break;
    size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    const std::string_view line = Trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      ReadCommentLine(line, file, line_number, &table);
      continue;
    }
    const std::vector<std::string_view> cells = SplitCells(line);
    if (!have_header) {
      have_header = true;
      ReadHeaderLine(cells, file, line_number, &table);
    } else {
      ReadDataRow(cells, file, line_number, &table);
    }
  }
  if (!have_header) throw CsvError(file, 0, 0, "", "no header line (file empty or all comments)");
  return table;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, 0, "", "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

CsvTable ReadCsvTable(const std::string& path) { return ParseCsvTable(ReadTextFile(path), path); }

std::optional<double> ConversionFactor(const ColumnName& from, std::string_view to,
                                       std::string* error) {
  std::string unit_error;
  const std::optional<units::Unit> target = ParseColumnUnit(to, &unit_error);
  if (!target) {
    if (error) *error = unit_error;
    return std::nullopt;
  }
  if (!(target->dimension == from.parsed.dimension)) {
    if (error) {
      *error = "wrong units: '" + from.unit + "' (" + from.parsed.dimension.ToString() +
               ") cannot be converted to '" + std::string(to) + "' (" +
               target->dimension.ToString() + ")";
    }
    return std::nullopt;
  }
  return from.parsed.factor / target->factor;
}

}  // namespace railopt::signal
