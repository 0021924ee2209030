#include <railopt/signal/measured_psd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <railopt/core/format.h>

namespace railopt::signal {
namespace {

std::optional<double> ParseNumber(const std::string& text) {
  double value = 0.0;
  const auto [end, status] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (status != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

}  // namespace

const Channel* MeasuredPsd::Find(std::string_view name) const {
  for (const Channel& channel : channels) {
    if (channel.column.name == name) return &channel;
  }
  for (const Channel& channel : channels) {
    if (channel.column.quantity == name) return &channel;
  }
  return nullptr;
}

bool MeasuredPsdReadOptions::IsValid(std::string* error) const {
  if (averages && !(std::isfinite(*averages) && *averages >= 1.0)) {
    if (error) *error = "averages must be >= 1";
    return false;
  }
  return true;
}

namespace {

// The averages and equivalent degrees of freedom of a measured PSD, from the
// file's "# averages" / "# edof" lines and the caller's options.
void ReadAveragesAndDof(const CsvTable& table, const std::string& file,
                        const MeasuredPsdReadOptions& options, MeasuredPsd* psd) {
  std::optional<double> file_averages;
  if (auto it = table.metadata.find("averages"); it != table.metadata.end()) {
    const int line = table.metadata_lines.at("averages");
    file_averages = ParseNumber(it->second);
    if (!file_averages || *file_averages < 1.0) {
      throw CsvError(file, line, 0, "", "'# averages = " + it->second + "' must be a number >= 1");
    }
    if (options.averages && *options.averages != *file_averages) {
      throw CsvError(file, line, 0, "",
                     "the file says averages = " + FormatNumber(*file_averages) +
                         " but the caller (study) says " + FormatNumber(*options.averages));
    }
  }
  if (options.averages) {
    psd->averages = *options.averages;
  } else if (file_averages) {
    psd->averages = *file_averages;
  } else {
    throw CsvError(file, 0, 0, "",
                   "number of averages unknown: give '# averages = N' in the file or "
                   "`averages` in the study");
  }
  psd->edof = 2.0 * psd->averages;
  if (auto it = table.metadata.find("edof"); it != table.metadata.end()) {
    const std::optional<double> edof = ParseNumber(it->second);
    if (!edof || !(*edof > 0.0) || *edof > 2.0 * psd->averages * (1.0 + 1e-9)) {
      throw CsvError(file, table.metadata_lines.at("edof"), 0, "",
                     "'# edof = " + it->second + "' must be a number in (0, 2 x averages = " +
                         FormatNumber(2.0 * psd->averages) + "]");
    }
    psd->edof = *edof;
  }
}

}  // namespace

MeasuredPsd ParseMeasuredPsdCsv(std::string_view text, const std::string& file,
                                const MeasuredPsdReadOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw CsvError(file, 0, 0, "", error);
  CsvTable table = ParseCsvTable(text, file);
  const int header_line = table.header_line;
  const std::optional<ColumnName> frequency = SplitColumnName(table.header[0], &error);
  if (!frequency || frequency->quantity != "frequency") {
    throw CsvError(file, header_line, 1, table.header[0],
                   "the first column must be the frequency, 'frequency_hz'" +
                       (frequency ? std::string() : " (" + error + ")"));
  }
  if (!(frequency->parsed.dimension == units::Dimension{0, 0, -1, 0})) {
    throw CsvError(file, header_line, 1, table.header[0],
                   "wrong units: '" + frequency->unit + "' is not a frequency unit (" +
                       frequency->parsed.dimension.ToString() + ")");
  }
  if (table.header.size() < 2) {
    throw CsvError(file, header_line, 0, "", "no PSD column: the header has only the frequency");
  }
  MeasuredPsd psd;
  psd.source = file;
  psd.header_line = header_line;
  psd.lines = table.lines;
  const size_t n = table.rows();
  if (n < 2) {
    throw CsvError(file, n == 0 ? header_line : table.lines.back(), 0, "",
                   "too short: " + std::to_string(n) + " frequencies, at least 2 needed");
  }
  psd.frequency_hz = table.columns[0];
  for (double& f : psd.frequency_hz) f *= frequency->parsed.factor;
  for (size_t r = 0; r < n; ++r) {
    if (psd.frequency_hz[r] < 0.0) {
      throw CsvError(file, table.lines[r], 1, table.header[0],
                     "negative frequency " + FormatNumber(table.columns[0][r]));
    }
    if (r > 0 && !(psd.frequency_hz[r] > psd.frequency_hz[r - 1])) {
      throw CsvError(file, table.lines[r], 1, table.header[0],
                     "frequency not increasing: " + FormatNumber(table.columns[0][r]) + " after " +
                         FormatNumber(table.columns[0][r - 1]) + " on line " +
                         std::to_string(table.lines[r - 1]));
    }
  }
  for (size_t c = 1; c < table.header.size(); ++c) {
    const int column_index = static_cast<int>(c + 1);
    std::optional<ColumnName> column = SplitColumnName(table.header[c], &error);
    if (!column && options.allow_unitless && table.header[c].find('_') == std::string::npos) {
      column = ColumnName{table.header[c], table.header[c], "", units::Unit{}};
    }
    if (!column) throw CsvError(file, header_line, column_index, table.header[c], error);
    for (const Channel& previous : psd.channels) {
      if (previous.column.quantity == column->quantity) {
        throw CsvError(file, header_line, column_index, table.header[c],
                       "quantity '" + column->quantity + "' also in column " +
                           std::to_string(previous.column_index));
      }
    }
    for (size_t r = 0; r < n; ++r) {
      if (table.columns[c][r] < 0.0) {
        throw CsvError(
            file, table.lines[r], column_index, table.header[c],
            "negative PSD " + FormatNumber(table.columns[c][r]) + " (a one-sided density is >= 0)");
      }
    }
    psd.channels.push_back(Channel{*column, column_index, std::move(table.columns[c])});
  }

  ReadAveragesAndDof(table, file, options, &psd);
  return psd;
}

MeasuredPsd ReadMeasuredPsdCsv(const std::string& path, const MeasuredPsdReadOptions& options) {
  return ParseMeasuredPsdCsv(ReadTextFile(path), path, options);
}

ride::Spectrum PsdSpectrum(const MeasuredPsd& psd, std::string_view name_with_unit) {
  std::string error;
  const std::optional<ColumnName> wanted = SplitColumnName(name_with_unit, &error);
  if (!wanted) throw CsvError(psd.source, 0, 0, "", "requested PSD: " + error);
  const Channel* channel = psd.Find(wanted->quantity);
  if (channel == nullptr) {
    std::string available;
    for (const Channel& c : psd.channels) available += " '" + c.column.name + "'";
    throw CsvError(psd.source, 0, 0, "",
                   "no PSD column '" + wanted->quantity + "' (asked for '" +
                       std::string(name_with_unit) + "'); the file has" + available);
  }
  const std::optional<double> factor = ConversionFactor(channel->column, wanted->unit, &error);
  if (!factor) {
    throw CsvError(psd.source, psd.header_line, channel->column_index, channel->column.name,
                   error + " (asked for '" + std::string(name_with_unit) + "')");
  }
  ride::Spectrum spectrum{psd.frequency_hz, channel->values};
  for (double& v : spectrum.psd) v *= *factor * *factor;
  return spectrum;
}

MeasuredPsd MeasuredPsdFromWelch(const std::vector<PsdEstimate>& estimates,
                                 const std::string& source) {
  RAILOPT_CHECK(!estimates.empty(), "no estimates");
  const PsdEstimate& first = estimates.front();
  const size_t begin = static_cast<size_t>(first.first_reliable_bin);
  const size_t end = first.psd.size() - 1;  // without Nyquist (or the last bin)
  RAILOPT_CHECK(end > begin + 1, "too few bins");
  MeasuredPsd psd;
  psd.source = source;
  psd.averages = first.plan.segments;
  psd.edof = first.plan.edof;
  psd.frequency_hz.assign(first.frequency_hz.begin() + static_cast<long>(begin),
                          first.frequency_hz.begin() + static_cast<long>(end));
  psd.lines.assign(psd.frequency_hz.size(), 0);
  int column_index = 1;
  for (const PsdEstimate& estimate : estimates) {
    RAILOPT_CHECK(estimate.frequency_hz == first.frequency_hz &&
                      estimate.plan.segments == first.plan.segments &&
                      estimate.first_reliable_bin == first.first_reliable_bin,
                  "estimates of different plans");
    std::string error;
    const std::optional<ColumnName> column = SplitColumnName(estimate.name, &error);
    RAILOPT_CHECK(column.has_value(), error);
    psd.channels.push_back(
        Channel{*column, ++column_index,
                std::vector<double>(estimate.psd.begin() + static_cast<long>(begin),
                                    estimate.psd.begin() + static_cast<long>(end))});
  }
  return psd;
}

void WriteMeasuredPsdCsv(const std::string& path, const std::vector<double>& frequency_hz,
                         const std::vector<std::string>& names,
                         const std::vector<std::vector<double>>& psd, double averages, double edof,
                         const std::vector<std::string>& comments) {
  RAILOPT_CHECK(names.size() == psd.size(), "one name per PSD column");
  for (const auto& column : psd) {
    RAILOPT_CHECK(column.size() == frequency_hz.size(), "PSD column length");
  }
  std::ofstream out(path);
  if (!out) throw CsvError(path, 0, 0, "", "cannot open file for writing");
  for (const std::string& comment : comments) out << "# " << comment << "\n";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.10g", averages);
  out << "# averages = " << buffer << "\n";
  std::snprintf(buffer, sizeof(buffer), "%.10g", edof);
  out << "# edof = " << buffer << "\n";
  out << "frequency_hz";
  for (const std::string& name : names) out << "," << name;
  out << "\n";
  for (size_t r = 0; r < frequency_hz.size(); ++r) {
    std::snprintf(buffer, sizeof(buffer), "%.10g", frequency_hz[r]);
    out << buffer;
    for (const auto& column : psd) {
      std::snprintf(buffer, sizeof(buffer), ",%.10g", column[r]);
      out << buffer;
    }
    out << "\n";
  }
  if (!out) throw CsvError(path, 0, 0, "", "write failed");
}

}  // namespace railopt::signal
