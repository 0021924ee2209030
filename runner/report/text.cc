#include <railopt/runner/report/text.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <railopt/core/format.h>
#include <railopt/optim/scenarios.h>
#include <railopt/runner/report/svg/svg_plot.h>

namespace railopt::runner::report {

std::string Esc(const std::string& text) { return svg::EscapeXml(text); }

std::string Fmt(double value, int digits) { return FormatNumber(value, digits, "–"); }

std::string JsonText(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return Fmt(v.get<double>(), 6);
  if (v.is_null()) return "–";
  return v.dump();
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

NamePart SplitUnit(const std::string& name) {
  // A scenario study's names (include/railopt/optim/scenarios.h): the unit of the metric they
  // carry, and a label that says which scenario or aggregate.
  if (const auto scenario_metric = optim::ParseScenarioMetric(name)) {
    NamePart part = SplitUnit(scenario_metric->metric);
    part.label = scenario_metric->kind == optim::ScenarioMetric::Kind::kInScenario
                     ? part.label + " @ " + scenario_metric->scenario
                     : std::string(optim::AggregateName(scenario_metric->kind)) + " " + part.label;
    return part;
  }
  static const std::vector<std::pair<std::string, std::string>> kSuffixes = {
      {"_rad2_s4_hz", "rad²/s⁴/Hz"},
      {"_ft2_s2_hz", "ft²/s²/Hz"},
      {"_g2_hz", "g²/Hz"},
      {"_in2_hz", "in²/Hz"},
      {"_lb2_hz", "lb²/Hz"},
      {"_kw_per_car", "kW per car"},
      {"_hp_per_car", "hp per car"},
      {"_cfm_per_car", "cfm per car"},
      {"_lbm_s", "lbm/s"},
      {"_rad_s2", "rad/s²"},
      {"_m_s2", "m/s²"},
      {"_in_s", "in/s"},
      {"_ft_s", "ft/s"},
      {"_1_s", "1/s"},
      {"_psia", "psia"},
      {"_in2", "in²"},
      {"_mph", "mph"},
      {"_hz", "Hz"},
      {"_kw", "kW"},
      {"_cfm", "cfm"},
      {"_lb", "lb"},
      {"_in", "in"},
      {"_g", "g"},
      {"_s", "s"},
  };
  NamePart part{name, ""};
  for (const auto& [suffix, unit] : kSuffixes) {
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      part = {name.substr(0, name.size() - suffix.size()), unit};
      break;
    }
  }
  std::replace(part.label.begin(), part.label.end(), '_', ' ');
  return part;
}

std::string MetricLabel(const std::string& name) {
  const NamePart part = SplitUnit(name);
  return part.unit.empty() ? part.label : part.label + " (" + part.unit + ")";
}

std::string ShortLabel(const std::string& metric) { return SplitUnit(metric).label; }

std::string WithoutUnit(const std::string& label) {
  const size_t open = label.rfind(" (");
  return open != std::string::npos && label.back() == ')' ? label.substr(0, open) : label;
}

}  // namespace railopt::runner::report
