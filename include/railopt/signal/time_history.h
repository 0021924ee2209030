// Ride-test time histories from CSV: the input of Welch PSDs for identification.
//
// File convention (docs/signal.md "Time histories"):
//   # Amcoach, Baltimore-Wilmington, 80 mph          <- '#' lines are comments
//   time_s,front_accel_g,rear_accel_g,string_pot_in  <- header
//   0.000,0.0123,-0.0040,0.012
//   0.005,...
// The first column is the time, "time_<unit>" with a time unit (s, ms, ...); it is
// converted to seconds. Every other column is a channel "<quantity>_<unit>"; its
// values are kept in the unit of the file (the unit is part of the name, as for
// every railopt output) and converted on request with ChannelValues().
// Sampling must be uniform: time strictly increasing, each step within
// `sampling_tolerance` of the median step (a longer step is a gap, a shorter one
// irregular sampling).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <railopt/signal/csv.h>

namespace railopt::signal {

// One named column of a file (a channel of a time history, a PSD column, ...).
struct Channel {
  ColumnName column;           // "front_accel_g": quantity "front_accel", unit "g"
  int column_index = 0;        // 1-based column in the file, for error messages
  std::vector<double> values;  // in column.unit (a PSD column: column.unit^2/Hz)
};

struct TimeHistory {
  std::string source;           // the file (or label) it was read from
  std::vector<double> time_s;   // s, uniform, strictly increasing
  std::vector<int> lines;       // 1-based file line of each sample
  int header_line = 0;          // 1-based file line of the header
  double sample_rate_hz = 0.0;  // (n - 1) / (t_last - t_first), Hz
  std::vector<Channel> channels;

  size_t size() const { return time_s.size(); }
  // Record length n / fs, s (each sample stands for one interval).
  double duration_s() const;
  // The channel whose whole name is `name` ("front_accel_g"), or whose quantity is
  // `name` ("front_accel"); nullptr if none.
  const Channel* Find(std::string_view name) const;
};

struct TimeHistoryReadOptions {
  // Allowed deviation of each time step from the median step, as a fraction of it.
  // Default 1 %: times printed with 4+ significant digits at 200 Hz are exact to
  // far better; a lost sample is a 100 % deviation.
  double sampling_tolerance = 0.01;
  // Fewest samples accepted (a record shorter than a Welch segment is rejected
  // later, by PlanWelch, with the resolution in the message).
  int min_samples = 2;
  bool IsValid(std::string* error) const;
};

// Parses a time-history CSV. Throws CsvError naming the file, line and column for:
// the first column not "time_<time unit>", a channel without a known unit, no
// channel, ragged rows, empty/non-numeric/NaN cells, time not strictly increasing,
// a gap or irregular step, fewer than min_samples rows.
TimeHistory ParseTimeHistoryCsv(std::string_view text, const std::string& file,
                                const TimeHistoryReadOptions& options = {});
TimeHistory ReadTimeHistoryCsv(const std::string& path, const TimeHistoryReadOptions& options = {});

// Whether the header of CSV text (its first line that is neither blank nor a
// comment) begins with a "time_" column: a time history rather than a PSD table.
bool HasTimeHistoryHeader(std::string_view text);

// The values of the channel a caller asks for by "<quantity>_<unit>", converted to
// that unit: ChannelValues(history, "front_accel_g") finds quantity "front_accel"
// (in whatever unit the file has it) and converts to g. Throws CsvError (line of
// the header) when the quantity is missing or its unit has another dimension.
std::vector<double> ChannelValues(const TimeHistory& history, std::string_view name_with_unit);

// Writes `history` in the format above (times with 9 decimals, values with 10
// significant digits), with optional comment lines.
void WriteTimeHistoryCsv(const std::string& path, const TimeHistory& history,
                         const std::vector<std::string>& comments = {});

}  // namespace railopt::signal
