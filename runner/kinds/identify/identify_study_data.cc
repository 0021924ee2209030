// The [[data]] entries of an identify study: each entry's file (a
// measured-PSD table or a time history's Welch PSDs), its channels and its
// assignments, as one run of the fit (docs/identification.md).
#include "identify_study_data.h"

#include <filesystem>
#include <set>

#include <railopt/model/spectral.h>
#include <railopt/runner/kinds/ride_test/ride_test_study.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>
#include <railopt/signal/csv.h>
#include <railopt/signal/measured_psd.h>

namespace railopt::runner::identify_detail {
namespace {

// One channel of a run: `column` of the data file (rows: the bins in the band)
// as the model output `output_node` names, converted to the output's unit.
identify::FitChannel ReadChannel(const DataContext& data, const std::string& context,
                                 const std::string& column, const toml::node& output_node,
                                 const signal::MeasuredPsd& psd, const std::string& file,
                                 const std::vector<size_t>& rows) {
  const SourceLocation where = Where(data.path, output_node);
  const auto output = output_node.value<std::string>();
  if (!output)
    throw UserError(where, context + "channels." + column, "expected a model output name (string)");
  const std::vector<SpectralOutput> known = data.model.spectral()->Outputs();
  const SpectralOutput* spec = nullptr;
  for (const auto& o : known) {
    if (o.name == *output) {
      spec = &o;
      break;
    }
  }
  if (spec == nullptr) {
    std::string list;
    for (const auto& o : known) list += (list.empty() ? "" : ", ") + o.name;
    throw UserError(where, context + "channels." + column,
                    "the " + std::string(data.model.name()) + " model has no output PSD '" +
                        *output + "' (known: " + list + ")");
  }
  const signal::Channel* channel = psd.Find(column);
  if (channel == nullptr) {
    std::string list;
    for (const auto& c : psd.channels) list += (list.empty() ? "" : ", ") + c.column.name;
    throw UserError(where, context + "channels." + column,
                    "no column '" + column + "' in " + file + " (columns: " + list + ")");
  }
  // Unit: the data column's unit converted to the output's (squared for a PSD);
  // a unitless column is in the output's unit.
  std::string error;
  const auto output_unit = signal::ParseColumnUnit(spec->unit, &error);
  RAILOPT_CHECK(output_unit.has_value(), "model output units parse: " + error);
  const bool unitless = channel->column.unit.empty();
  if (!unitless && !(channel->column.parsed.dimension == output_unit->dimension)) {
    throw UserError(where, context + "channels." + column,
                    "wrong units: column '" + channel->column.name + "' of " + file + " is in " +
                        channel->column.unit + ", the output '" + *output + "' in " + spec->unit);
  }
  const double factor = unitless ? 1.0 : channel->column.parsed.factor / output_unit->factor;
  identify::FitChannel fc;
  fc.name = column;
  fc.output = *output;
  for (size_t k : rows) {
    const double value = channel->values[k] * factor * factor;
    if (!(value > 0.0)) {
      throw signal::CsvError(file, psd.lines[k], channel->column_index, channel->column.name,
                             "PSD must be > 0 inside the fit band (log-spectral and Whittle "
                             "costs take its logarithm)");
    }
    fc.measured.push_back(value);
  }
  return fc;
}

// The assignments of a run: the study's set, the entry's own, the overrides.
std::vector<Assignment> RunAssignments(const DataContext& data, const toml::table& entry,
                                       const std::string& context) {
  std::vector<Assignment> assignments = data.common;
  if (const toml::node* set = entry.get("set")) {
    const auto own = InlineAssignments(data.path, *set, context + "set");
    assignments.insert(assignments.end(), own.begin(), own.end());
  }
  assignments.insert(assignments.end(), data.options.overrides.begin(),
                     data.options.overrides.end());
  return assignments;
}

// How to read an entry's data file: its averages, if given.
signal::MeasuredPsdReadOptions ReadOptionsOf(const DataContext& data, const toml::table& entry,
                                             const std::string& context) {
  signal::MeasuredPsdReadOptions read;
  if (entry.get("averages") != nullptr) {
    read.averages = GetNumber(data.path, entry, "averages", context, true);
    std::string error;
    if (!read.IsValid(&error))
      throw UserError(Where(data.path, *entry.get("averages")), context + "averages", error);
  }
  return read;
}

// The `channels` table of an entry (checked to be a non-empty table).
const toml::table& ChannelsOf(const DataContext& data, const toml::table& entry,
                              const std::string& context) {
  const toml::node* channels_node = entry.get("channels");
  if (channels_node == nullptr)
    throw UserError(Where(data.path, entry), context + "channels", "missing key");
  const auto* channels = channels_node->as_table();
  if (channels == nullptr || channels->empty()) {
    throw UserError(Where(data.path, *channels_node), context + "channels",
                    "expected { data_column = \"model_output\", ... }");
  }
  return *channels;
}

// The PSDs of an entry's file: a measured-PSD table as read (unitless columns
// allowed), or a time history's Welch PSDs of the mapped channels by [welch],
// with their true degrees of freedom.
signal::MeasuredPsd ReadRunPsd(const DataContext& data, const toml::table& entry,
                               const std::string& context, const std::string& file,
                               const toml::table& channels, signal::MeasuredPsdReadOptions read) {
  const std::string text = signal::ReadTextFile(file);
  if (!signal::HasTimeHistoryHeader(text)) {
    read.allow_unitless = true;
    return signal::ParseMeasuredPsdCsv(text, file, read);
  }
  if (const toml::node* averages = entry.get("averages")) {
    throw UserError(Where(data.path, *averages), context + "averages",
                    "a time history's PSDs take their segments from [welch]; drop averages");
  }
  const signal::TimeHistory history = signal::ParseTimeHistoryCsv(text, file);
  std::vector<std::string> names;
  for (const auto& [column_key, output_node] : channels) {
    const signal::Channel* channel = history.Find(column_key.str());
    names.push_back(channel == nullptr ? std::string(column_key.str()) : channel->column.name);
  }
  const signal::TimeHistory selected = SelectChannels(history, names);
  signal::RideTestOptions options;
  options.welch = data.welch;
  options.iso2631 = options.en12299 = options.sperling = false;
  const signal::RideTestAnalysis analysis = signal::AnalyzeRideTest(selected, options);
  std::vector<signal::PsdEstimate> estimates;
  for (const auto& c : analysis.channels) estimates.push_back(c.psd);
  signal::MeasuredPsd psd = signal::MeasuredPsdFromWelch(estimates, file);
  psd.header_line = history.header_line;
  return psd;
}

// A unitless PSD column takes the unit of the output it is mapped to; one mapped
// to none has no unit at all.
void CheckUnitlessColumnsMapped(const signal::MeasuredPsd& psd, const toml::table& channels) {
  for (const signal::Channel& c : psd.channels) {
    if (!c.column.unit.empty() || channels.contains(c.column.name)) continue;
    throw signal::CsvError(psd.source, psd.header_line, c.column_index, c.column.name,
                           "no unit in column name '" + c.column.name +
                               "', and it is mapped to no model output (a unitless PSD column "
                               "is in the unit of the output it is mapped to in channels)");
  }
}

// One [[data]] entry as a run: the model resolved, the bins in the band and
// the channels. `name` is already checked to be unique.
PlannedRun ReadRun(const DataContext& data, const toml::table& entry, const std::string& context,
                   const std::string& file, const std::string& name) {
  const std::vector<Assignment> assignments = RunAssignments(data, entry, context);
  const signal::MeasuredPsdReadOptions read = ReadOptionsOf(data, entry, context);
  const toml::table& channels = ChannelsOf(data, entry, context);
  if (!std::filesystem::exists(file)) {
    throw UserError(Where(data.path, *entry.get("file")), context + "file",
                    "file not found: " + file);
  }
  const signal::MeasuredPsd psd = ReadRunPsd(data, entry, context, file, channels, read);
  ResolvedModel resolved = Resolve(data.model_study, assignments);
  identify::FitRun fit_run{.name = name,
                           .base = resolved.parameters,
                           .frequency_hz = {},
                           .channels = {},
                           .edof = psd.edof,
                           .source = file};
  PlannedRun plan{std::move(resolved), std::move(fit_run)};
  std::vector<size_t> rows;
  for (size_t k = 0; k < psd.frequency_hz.size(); ++k) {
    const double f = psd.frequency_hz[k];
    if (f > 0.0 && f >= data.band.lo && f <= data.band.hi) {
      rows.push_back(k);
      plan.run.frequency_hz.push_back(f);
    }
  }
  if (rows.size() < 2) {
    throw UserError(Where(data.path, *data.band.node), "fit.band_hz",
                    "fewer than 2 frequencies of " + file + " lie in the band [" +
                        std::to_string(data.band.lo) + ", " + std::to_string(data.band.hi) +
                        "] Hz");
  }
  for (const auto& [column_key, output_node] : channels) {
    plan.run.channels.push_back(
        ReadChannel(data, context, std::string(column_key.str()), output_node, psd, file, rows));
  }
  CheckUnitlessColumnsMapped(psd, channels);
  return plan;
}

}  // namespace

// The [[data]] entries as runs, in order.
std::vector<PlannedRun> ReadRuns(const DataContext& data, const toml::table& root) {
  const auto* entries = root["data"].as_array();
  if (entries == nullptr || entries->empty()) {
    throw UserError(SourceLocation{data.path, 0}, "data", "an identify study needs [[data]]");
  }
  std::vector<PlannedRun> planned;
  planned.reserve(entries->size());
  std::set<std::string> run_names;
  for (size_t i = 0; i < entries->size(); ++i) {
    const std::string context = "data[" + std::to_string(i) + "].";
    const auto* entry = (*entries)[i].as_table();
    if (entry == nullptr)
      throw UserError(Where(data.path, (*entries)[i]), context, "expected a table");
    CheckKeys(data.path, *entry, context, {"file", "name", "set", "channels", "averages"});
    const std::string file =
        RelativeTo(data.path, GetString(data.path, *entry, "file", context, true));
    const std::string name = GetString(data.path, *entry, "name", context, false,
                                       std::filesystem::path(file).stem().string());
    if (!run_names.insert(name).second) {
      throw UserError(Where(data.path, *entry), context + "name",
                      "two runs named '" + name + "' (give each [[data]] a distinct name)");
    }
    planned.push_back(ReadRun(data, *entry, context, file, name));
  }
  return planned;
}

}  // namespace railopt::runner::identify_detail
