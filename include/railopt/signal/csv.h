// Numeric CSV tables for ride-test data (time histories, measured PSDs, wheel/rail
// profiles) and the errors that point at the bad cell. The format is shared by the
// three readers (docs/signal.md "CSV files"):
//  - lines whose first non-blank character is '#' are comments; a comment of the
//    form "# key = value" is kept as metadata (key lower-cased), e.g. "# averages = 20";
//  - blank lines are skipped;
//  - the first other line is the header: comma-separated column names, each
//    "<quantity>_<unit>" (the unit is the text after the LAST underscore and must
//    be a unit of include/railopt/core/units.h, lower-case spellings such as "hz"
//    accepted (ParseColumnUnit), so it may use '/', '^', '-' but not '_':
//    "front_accel_g", "string_pot_in", "front_accel_in/s^2");
//  - every other line is a data row with exactly as many cells as the header,
//    each a finite decimal number (no empty cells, no NaN, no inf).
// Line endings may be LF or CRLF; spaces around cells are ignored.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::signal {

// Bad ride-test data. what() reads "FILE:LINE: column C 'NAME': MESSAGE" (the
// column part is left out for an error of a whole row or file). line is the 1-based
// line of the file, as an editor shows it (0: the file as a whole); column is
// 1-based (0: no particular column).
class CsvError : public UserError {
 public:
  CsvError(const std::string& file, int line, int column, const std::string& column_name,
           const std::string& message);

  const std::string& file() const { return where().file; }
  int line() const { return where().line; }
  int column() const { return column_; }
  const std::string& column_name() const { return column_name_; }

 private:
  int column_;
  std::string column_name_;
};

// A column header "<quantity>_<unit>" split at its last underscore.
struct ColumnName {
  std::string name;      // the whole header cell, e.g. "front_accel_g"
  std::string quantity;  // e.g. "front_accel"
  std::string unit;      // e.g. "g"
  units::Unit parsed;    // factor to the internal system and dimension
};

// Parses a unit as written in a column name: units::Parse, and when that fails the
// same with the lower-case spellings of units.h's capitalized atoms (hz -> Hz,
// kw -> kW, n -> N, pa -> Pa, kpa, mpa, w, k, degr), since column names are lower
// snake_case ("frequency_hz"); and "deg" (pi/180 rad, absent from units.h) as the
// first atom to the first power: "deg", "deg/s".
std::optional<units::Unit> ParseColumnUnit(std::string_view unit, std::string* error);

// Splits and parses `header`. Returns nullopt and sets *error when there is no
// underscore, the quantity or unit is empty, or the unit is unknown.
std::optional<ColumnName> SplitColumnName(std::string_view header, std::string* error);

// A numeric table as read, before any reader-specific checks.
struct CsvTable {
  std::string file;                             // label used in every error message
  std::vector<std::string> header;              // trimmed header cells
  int header_line = 0;                          // 1-based file line of the header
  std::vector<std::vector<double>> columns;     // columns[c][r]
  std::vector<int> lines;                       // 1-based file line of data row r
  std::map<std::string, std::string> metadata;  // "# key = value" comments
  std::map<std::string, int> metadata_lines;    // the line of each metadata key

  size_t rows() const { return lines.size(); }
};

// Parses CSV text. `file` labels the errors (a path, or e.g. "<memory>"). Throws
// CsvError for: no header, an empty or duplicate header cell, a ragged row, an
// empty cell, a cell that is not a number, a NaN or infinite cell, a repeated
// metadata key.
CsvTable ParseCsvTable(std::string_view text, const std::string& file);

// Reads and parses the file at `path` (CsvError with line 0 if it cannot be read).
CsvTable ReadCsvTable(const std::string& path);

// Reads the whole file at `path`; throws CsvError (line 0) if it cannot be opened.
std::string ReadTextFile(const std::string& path);

// The factor that converts a value in unit `from` (a column's unit) to the unit
// `to` that a caller asks for, or nullopt with *error when `to` is unknown or the
// dimensions differ ("wrong units").
std::optional<double> ConversionFactor(const ColumnName& from, std::string_view to,
                                       std::string* error);

}  // namespace railopt::signal
