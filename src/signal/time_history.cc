#include <railopt/signal/time_history.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <railopt/core/format.h>
#include <railopt/core/units.h>

namespace railopt::signal {

double TimeHistory::duration_s() const {
  if (sample_rate_hz <= 0.0) return 0.0;
  return static_cast<double>(time_s.size()) / sample_rate_hz;
}

const Channel* TimeHistory::Find(std::string_view name) const {
  for (const Channel& channel : channels) {
    if (channel.column.name == name) return &channel;
  }
  for (const Channel& channel : channels) {
    if (channel.column.quantity == name) return &channel;
  }
  return nullptr;
}

bool TimeHistoryReadOptions::IsValid(std::string* error) const {
  if (!(sampling_tolerance > 0.0 && sampling_tolerance < 0.5)) {
    if (error) *error = "sampling_tolerance must be in (0, 0.5)";
    return false;
  }
  if (min_samples < 2) {
    if (error) *error = "min_samples must be >= 2";
    return false;
  }
  return true;
}

TimeHistory ParseTimeHistoryCsv(std::string_view text, const std::string& file,
                                const TimeHistoryReadOptions& options) {
  std::string options_error;
  RAILOPT_CHECK(options.IsValid(&options_error), options_error);
  CsvTable table = ParseCsvTable(text, file);
  const int header_line = table.header_line;

  // Header: time_<time unit>, then at least one <quantity>_<unit>.
  std::string error;
  const std::optional<ColumnName> time_column = SplitColumnName(table.header[0], &error);
  if (!time_column || time_column->quantity != "time") {
    throw CsvError(file, header_line, 1, table.header[0],
                   "the first column must be the time, 'time_<unit>' such as 'time_s'" +
                       (time_column ? std::string() : " (" + error + ")"));
  }
  if (!(time_column->parsed.dimension == units::Dimension{0, 0, 1, 0})) {
    throw CsvError(file, header_line, 1, table.header[0],
                   "wrong units: '" + time_column->unit + "' is not a time unit (" +
                       time_column->parsed.dimension.ToString() + ")");
  }
  if (table.header.size() < 2) {
    throw CsvError(file, header_line, 0, "", "no channel: the header has only the time column");
  }
  TimeHistory history;
  history.source = file;
  for (size_t c = 1; c < table.header.size(); ++c) {
    const std::optional<ColumnName> column = SplitColumnName(table.header[c], &error);
    if (!column) throw CsvError(file, header_line, static_cast<int>(c + 1), table.header[c], error);
    for (const Channel& previous : history.channels) {
      if (previous.column.quantity == column->quantity) {
        throw CsvError(file, header_line, static_cast<int>(c + 1), table.header[c],
                       "quantity '" + column->quantity + "' also in column " +
                           std::to_string(previous.column_index));
      }
    }
    history.channels.push_back(
        Channel{*column, static_cast<int>(c + 1), std::move(table.columns[c])});
  }
  const size_t n = table.rows();
  if (n < static_cast<size_t>(options.min_samples)) {
    throw CsvError(file, n == 0 ? header_line : table.lines.back(), 0, "",
                   "too short: " + std::to_string(n) + " samples, at least " +
                       std::to_string(options.min_samples) + " needed");
  }

  // Time: strictly increasing and uniform.
  history.time_s.resize(n);
  for (size_t r = 0; r < n; ++r)
    history.time_s[r] = table.columns[0][r] * time_column->parsed.factor;
  history.lines = table.lines;
  history.header_line = header_line;
  const std::string& time_name = table.header[0];
  std::vector<double> steps(n - 1);
  for (size_t r = 1; r < n; ++r) {
    steps[r - 1] = history.time_s[r] - history.time_s[r - 1];
    if (!(steps[r - 1] > 0.0)) {
      throw CsvError(file, table.lines[r], 1, time_name,
                     "time not increasing: " + FormatNumber(table.columns[0][r]) + " after " +
                         FormatNumber(table.columns[0][r - 1]) + " on line " +
                         std::to_string(table.lines[r - 1]));
    }
  }
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (size_t r = 1; r < n; ++r) {
    const double deviation = steps[r - 1] / median - 1.0;
    if (std::abs(deviation) > options.sampling_tolerance) {
      const std::string what = deviation > 0.0 ? "gap in time" : "irregular sampling";
      throw CsvError(file, table.lines[r], 1, time_name,
                     what + ": step " + FormatNumber(steps[r - 1]) + " s from line " +
                         std::to_string(table.lines[r - 1]) + ", the sampling interval is " +
                         FormatNumber(median) + " s (" + FormatNumber(steps[r - 1] / median) +
                         " intervals)");
    }
  }
  history.sample_rate_hz = static_cast<double>(n - 1) / (history.time_s[n - 1] - history.time_s[0]);
  return history;
}

TimeHistory ReadTimeHistoryCsv(const std::string& path, const TimeHistoryReadOptions& options) {
  return ParseTimeHistoryCsv(ReadTextFile(path), path, options);
}

bool HasTimeHistoryHeader(std::string_view text) {
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    const size_t first = line.find_first_not_of(" \t\r");
    start = end + 1;
    if (first == std::string_view::npos || line[first] == '#') continue;
    return line.substr(first).starts_with("time_");
  }
  return false;
}

std::vector<double> ChannelValues(const TimeHistory& history, std::string_view name_with_unit) {
  std::string error;
  const std::optional<ColumnName> wanted = SplitColumnName(name_with_unit, &error);
  if (!wanted) throw CsvError(history.source, 0, 0, "", "requested channel: " + error);
  const Channel* channel = history.Find(wanted->quantity);
  if (channel == nullptr) {
    std::string available;
    for (const Channel& c : history.channels) available += " '" + c.column.name + "'";
    throw CsvError(history.source, 0, 0, "",
                   "no channel '" + wanted->quantity + "' (asked for '" +
                       std::string(name_with_unit) + "'); the file has" + available);
  }
  const std::optional<double> factor = ConversionFactor(channel->column, wanted->unit, &error);
  if (!factor) {
    throw CsvError(history.source, history.header_line, channel->column_index, channel->column.name,
                   error + " (asked for '" + std::string(name_with_unit) + "')");
  }
  std::vector<double> out = channel->values;
  for (double& v : out) v *= *factor;
  return out;
}

void WriteTimeHistoryCsv(const std::string& path, const TimeHistory& history,
                         const std::vector<std::string>& comments) {
  std::ofstream out(path);
  if (!out) throw CsvError(path, 0, 0, "", "cannot open file for writing");
  for (const std::string& comment : comments) out << "# " << comment << "\n";
  out << "time_s";
  for (const Channel& channel : history.channels) out << "," << channel.column.name;
  out << "\n";
  char buffer[64];
  for (size_t r = 0; r < history.size(); ++r) {
    std::snprintf(buffer, sizeof(buffer), "%.9f", history.time_s[r]);
    out << buffer;
    for (const Channel& channel : history.channels) {
      std::snprintf(buffer, sizeof(buffer), ",%.10g", channel.values[r]);
      out << buffer;
    }
    out << "\n";
  }
  if (!out) throw CsvError(path, 0, 0, "", "write failed");
}

}  // namespace railopt::signal
