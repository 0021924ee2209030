#include "json_api.h"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include <railopt/core/error.h>

namespace railopt::runner::serve {
namespace {

// Most cases one page may ask for: a page is a table, not an export (that is
// `railopt cases --csv`).
constexpr std::int64_t kMaxPageCases = 500;

std::string Parameter(const std::multimap<std::string, std::string>& parameters,
                      const std::string& key) {
  const auto it = parameters.find(key);
  return it == parameters.end() ? "" : it->second;
}

std::int64_t Integer(const std::multimap<std::string, std::string>& parameters,
                     const std::string& key, std::int64_t fallback) {
  const std::string text = Parameter(parameters, key);
  return text.empty() ? fallback : WholeNumber(key, text);
}

}  // namespace

std::int64_t WholeNumber(const std::string& key, const std::string& text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < 0) {
    throw UserError(SourceLocation{"<request>", 0}, key,
                    "expected a whole number >= 0, got '" + text + "'");
  }
  return value;
}

nlohmann::json EntryJson(const StudyEntry& e) {
  std::error_code error;
  return {{"id", e.id},
          {"directory", e.directory},
          {"is_study", e.is_study},
          {"error", e.error},
          {"note", e.note},
          {"kind", e.kind},
          {"name", e.name},
          {"status", e.status},
          {"recorded_status", e.recorded_status},
          {"evaluations", e.evaluations},
          {"expected_evaluations", e.expected_evaluations},
          {"max_wall_time_s", e.max_wall_time_s},
          {"elapsed_s", e.elapsed_s},
          {"evaluations_per_s", e.evaluations_per_s},
          {"eta_s", e.eta_s},
          {"has_report", std::filesystem::is_regular_file(
                             std::filesystem::path(e.directory) / "report.html", error)}};
}

nlohmann::json IndexJson(const std::vector<StudyEntry>& entries) {
  nlohmann::json studies = nlohmann::json::array();
  for (const auto& e : entries) studies.push_back(EntryJson(e));
  return {{"read_only", true}, {"studies", std::move(studies)}};
}

nlohmann::json ErrorJson(const std::string& message) { return {{"error", message}}; }

CaseQuery QueryFromParameters(const std::multimap<std::string, std::string>& parameters) {
  CaseQuery q;
  q.where = Parameter(parameters, "where");
  const std::string order = Parameter(parameters, "order");
  if (!order.empty()) q.order_by = order;
  q.descending = Parameter(parameters, "desc") == "1";
  q.offset = Integer(parameters, "offset", 0);
  q.limit = std::clamp<std::int64_t>(Integer(parameters, "limit", 50), 1, kMaxPageCases);
  return q;
}

}  // namespace railopt::runner::serve
