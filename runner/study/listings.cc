#include <railopt/runner/study/listings.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

#include <railopt/model/model_registry.h>
#include <railopt/runner/base/json_values.h>
#include <railopt/runner/base/version_info.h>

namespace railopt::runner {
namespace {

nlohmann::json Stamped(const char* key, nlohmann::json entries) {
  nlohmann::json document = nlohmann::json::object();
  StampVersion(&document);
  document[key] = std::move(entries);
  return document;
}

nlohmann::json KeyJson(const ParameterSpec& spec, const ParameterSet& parameters) {
  const auto& where = parameters.Source(spec.key);
  nlohmann::json key = {{"key", spec.key},
                        {"value", ValueJson(parameters.Value(spec.key))},
                        {"unit", spec.unit},
                        {"range", spec.RangeText()},
                        {"source", where.file.empty() ? "default" : where.ToString()},
                        {"description", spec.description}};
  if (!spec.symbol.empty()) key["symbol"] = spec.symbol;
  if (!spec.choices.empty()) key["choices"] = spec.choices;
  return key;
}

}  // namespace

std::string ModelsListing() {
  std::ostringstream out;
  size_t width = 0;
  for (const auto& name : ModelNames()) width = std::max(width, name.size());
  for (const auto& name : ModelNames()) {
    out << std::left << std::setw(static_cast<int>(width + 2)) << name
        << MakeModel(name)->description() << "\n";
  }
  return out.str();
}

nlohmann::json ModelsJson() {
  nlohmann::json models = nlohmann::json::array();
  for (const auto& name : ModelNames()) {
    models.push_back(
        {{"name", name}, {"description", std::string(MakeModel(name)->description())}});
  }
  return Stamped("models", std::move(models));
}

nlohmann::json KeysJson(const ResolvedModel& resolved) {
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& spec : resolved.model->schema().specs()) {
    keys.push_back(KeyJson(spec, resolved.parameters));
  }
  nlohmann::json document = Stamped("keys", std::move(keys));
  document["model"] = resolved.model->name();
  return document;
}

nlohmann::json RecordedCaseJson(const RecordedCase& recorded) {
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& [key, value] : recorded.inputs) inputs[key] = NumberJson(value);
  auto numbers = [](const std::vector<double>& values) {
    nlohmann::json array = nlohmann::json::array();
    for (double value : values) array.push_back(NumberJson(value));
    return array;
  };
  nlohmann::json entry = {{"id", recorded.id},
                          {"status", ToString(recorded.status)},
                          {"reason", recorded.reason},
                          {"inputs", inputs},
                          {"metrics", MetricsJson(recorded.metrics)},
                          {"wall_time_s", recorded.wall_time_s},
                          {"thread", recorded.thread}};
  if (recorded.objectives.empty()) {
    entry["objective"] = NumberJson(recorded.objective);
  } else {
    entry["objectives"] = numbers(recorded.objectives);
  }
  entry["constraints"] = numbers(recorded.constraints);
  entry["equalities"] = numbers(recorded.equalities);
  return entry;
}

nlohmann::json CasesJson(const std::vector<RecordedCase>& cases) {
  nlohmann::json entries = nlohmann::json::array();
  for (const auto& recorded : cases) entries.push_back(RecordedCaseJson(recorded));
  return Stamped("cases", std::move(entries));
}

}  // namespace railopt::runner
