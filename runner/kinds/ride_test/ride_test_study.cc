#include <railopt/runner/kinds/ride_test/ride_test_study.h>

#include <toml++/toml.h>
#include <filesystem>
#include <optional>

#include <chrono>

#include <railopt/runner/data/data_entries.h>
#include <railopt/runner/data/welch_section.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

bool GetBool(const std::string& path, const toml::table& table, const std::string& key,
             const std::string& context, bool fallback) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return fallback;
  const auto value = node->value<bool>();
  if (!value) throw UserError(Where(path, *node), context + key, "expected true or false");
  return *value;
}

// `channels = ["front_accel_g", ...]`: each a "<quantity>_<unit>".
std::vector<std::string> ParseChannelList(const std::string& path, const toml::table& entry,
                                          const std::string& context) {
  const toml::node* node = entry.get("channels");
  if (node == nullptr) return {};
  const auto* list = node->as_array();
  if (list == nullptr || list->empty()) {
    throw UserError(Where(path, *node), context + "channels",
                    "expected a list of channel names, e.g. [\"front_accel_g\"]");
  }
  std::vector<std::string> channels;
  for (const toml::node& item : *list) {
    const auto name = item.value<std::string>();
    std::string error;
    if (!name || !signal::SplitColumnName(*name, &error)) {
      throw UserError(Where(path, item), context + "channels",
                      "a channel is named \"<quantity>_<unit>\" (e.g. \"front_accel_g\"): " +
                          (name ? "'" + *name + "': " + error : std::string("expected a string")));
    }
    channels.push_back(*name);
  }
  return channels;
}

std::vector<RideTestData> ParseData(const std::string& path, const toml::table& root) {
  std::vector<RideTestData> data;
  for (const DataEntry& entry :
       ParseDataEntries(path, root, "ride-test", {"file", "name", "channels"})) {
    data.push_back({entry.file, entry.name, ParseChannelList(path, *entry.table, entry.context)});
  }
  return data;
}

void ParseIndices(const std::string& path, const toml::table* indices,
                  signal::RideTestOptions* options) {
  if (indices == nullptr) return;
  CheckKeys(path, *indices, "indices.", {"iso2631", "en12299", "sperling"});
  options->iso2631 = GetBool(path, *indices, "iso2631", "indices.", true);
  options->en12299 = GetBool(path, *indices, "en12299", "indices.", true);
  options->sperling = GetBool(path, *indices, "sperling", "indices.", true);
}

}  // namespace

std::unique_ptr<RideTestSpec> ParseRideTest(const StudySource& source, const RunOptions& options) {
  const std::string& path = source.path;
  auto spec = std::make_unique<RideTestSpec>();
  const toml::table root =
      ParseDataStudy(source, options, {"study", "data", "welch", "indices"}, spec.get());
  spec->data = ParseData(path, root);
  spec->options.welch = ParseWelchSection(path, root["welch"].as_table());
  ParseIndices(path, root["indices"].as_table(), &spec->options);
  return spec;
}

signal::TimeHistory SelectChannels(const signal::TimeHistory& history,
                                   const std::vector<std::string>& channels) {
  if (channels.empty()) return history;
  signal::TimeHistory selected = history;
  selected.channels.clear();
  for (const std::string& name : channels) {
    std::string error;
    const std::optional<signal::ColumnName> wanted = signal::SplitColumnName(name, &error);
    const signal::Channel* found = history.Find(wanted ? wanted->quantity : name);
    if (found == nullptr) {
      std::string available;
      for (const auto& c : history.channels) available += " '" + c.column.name + "'";
      throw signal::CsvError(history.source, history.header_line, 0, "",
                             "no channel '" + name + "' in the file; it has" + available);
    }
    if (!wanted) {  // asked for by quantity alone: as the file has it
      selected.channels.push_back(*found);
      continue;
    }
    selected.channels.push_back(
        signal::Channel{*wanted, found->column_index, signal::ChannelValues(history, name)});
  }
  return selected;
}

StudyResult RunRideTest(const RideTestSpec& spec, const RunOptions& /*options*/) {
  StudyResult result;
  result.path = spec.source.path;
  result.name = spec.name;
  result.title = spec.title;
  for (const RideTestData& data : spec.data) {
    const auto start = std::chrono::steady_clock::now();
    const signal::TimeHistory history =
        SelectChannels(signal::ReadTimeHistoryCsv(data.file), data.channels);
    const signal::RideTestAnalysis analysis = signal::AnalyzeRideTest(history, spec.options);
    CaseResult c = RideTestCase(data, history, analysis, spec.options);
    c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.cases.push_back(std::move(c));
  }
  return result;
}

}  // namespace railopt::runner
