#include <railopt/runner/base/json_values.h>

#include <cmath>

namespace railopt::runner {

nlohmann::json ValueJson(const ParameterValue& value) {
  if (const auto* real = std::get_if<double>(&value)) return *real;
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return *integer;
  if (const auto* flag = std::get_if<bool>(&value)) return *flag;
  return std::get<std::string>(value);
}

nlohmann::json NumberJson(double value) {
  if (std::isfinite(value)) return value;
  return nullptr;
}

nlohmann::json MetricsJson(const Metrics& metrics) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [name, value] : metrics.items()) json[name] = NumberJson(value);
  return json;
}

}  // namespace railopt::runner
