#include <railopt/runner/verification.h>

#include <cmath>
#include <limits>

#include <railopt/runner/json_values.h>
#include <railopt/runner/recorder.h>

namespace railopt::runner {
namespace {

double NumberOf(const nlohmann::json& value) {
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

Metrics MetricsOf(const nlohmann::json& json) {
  Metrics metrics;
  if (!json.is_object()) return metrics;
  for (const auto& [name, value] : json.items()) metrics.Add(name, NumberOf(value));
  return metrics;
}

nlohmann::json DesignJson(const VerifiedDesign& d) {
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& [key, value] : d.inputs) inputs[key] = NumberJson(value);
  nlohmann::json difference = nlohmann::json::object();
  for (const auto& metric : SharedMetrics(d)) {
    difference[metric] =
        NumberJson(RelativeDifference(d.search.Get(metric), d.verify.metrics.Get(metric)));
  }
  nlohmann::json json = {{"role", d.role},
                         {"point", d.point},
                         {"inputs", inputs},
                         {"search_metrics", MetricsJson(d.search)},
                         {"evaluated", d.evaluated},
                         {"verify_status", ToString(d.verify.status)},
                         {"verify_metrics", MetricsJson(d.verify.metrics)},
                         {"relative_difference", difference}};
  if (!d.verify.ok()) json["verify_reason"] = d.verify.reason;
  return json;
}

VerifiedDesign DesignOf(const nlohmann::json& json) {
  VerifiedDesign d;
  d.role = json.value("role", std::string());
  if (json.contains("point") && json["point"].is_array()) {
    for (const auto& u : json["point"]) d.point.push_back(NumberOf(u));
  }
  if (json.contains("inputs") && json["inputs"].is_object()) {
    for (const auto& [key, value] : json["inputs"].items())
      d.inputs.emplace_back(key, NumberOf(value));
  }
  d.search = MetricsOf(json.value("search_metrics", nlohmann::json()));
  d.evaluated = json.value("evaluated", true);
  d.verify.status = StatusFromString(json.value("verify_status", std::string("ok")));
  d.verify.reason = json.value("verify_reason", std::string());
  d.verify.metrics = MetricsOf(json.value("verify_metrics", nlohmann::json()));
  return d;
}

}  // namespace

double RelativeDifference(double search, double verify) {
  if (!std::isfinite(search) || !std::isfinite(verify)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (search == 0.0) {
    return verify == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), verify);
  }
  return (verify - search) / std::fabs(search);
}

std::vector<std::string> SharedMetrics(const VerifiedDesign& design) {
  std::vector<std::string> shared;
  for (const auto& [name, value] : design.search.items()) {
    if (design.verify.metrics.Find(name) != nullptr) shared.push_back(name);
  }
  return shared;
}

nlohmann::json ToJson(const Verification& v) {
  nlohmann::json designs = nlohmann::json::array();
  for (const auto& d : v.verified) designs.push_back(DesignJson(d));
  return {{"model", v.model_file},
          {"designs", v.designs},
          {"search_model", v.search_model},
          {"verify_model", v.verify_model},
          {"skipped_keys", v.skipped_keys},
          {"note", v.note},
          {"evaluated", v.evaluated},
          {"replayed", v.replayed},
          {"failed", v.failed},
          {"verified", designs}};
}

Verification VerificationFromJson(const nlohmann::json& json) {
  Verification v;
  if (!json.is_object()) return v;
  v.model_file = json.value("model", std::string());
  v.designs = json.value("designs", std::string());
  v.search_model = json.value("search_model", std::string());
  v.verify_model = json.value("verify_model", std::string());
  if (json.contains("skipped_keys") && json["skipped_keys"].is_array()) {
    for (const auto& key : json["skipped_keys"]) {
      if (key.is_string()) v.skipped_keys.push_back(key.get<std::string>());
    }
  }
  v.note = json.value("note", std::string());
  v.evaluated = json.value("evaluated", 0L);
  v.replayed = json.value("replayed", 0L);
  v.failed = json.value("failed", 0L);
  if (json.contains("verified") && json["verified"].is_array()) {
    for (const auto& d : json["verified"]) {
      if (d.is_object()) v.verified.push_back(DesignOf(d));
    }
  }
  return v;
}

}  // namespace railopt::runner
