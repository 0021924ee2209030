#include <railopt/runner/design/verification.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <railopt/optim/corrected_problem.h>
#include <railopt/runner/base/json_values.h>
#include <railopt/runner/record/recorder.h>

namespace railopt::runner {
namespace {

constexpr double kNoNumber = std::numeric_limits<double>::quiet_NaN();

double NumberOf(const nlohmann::json& value) {
  return value.is_number() ? value.get<double>() : kNoNumber;
}

double NumberAt(const nlohmann::json& json, const char* key, double fallback = kNoNumber) {
  return json.contains(key) ? NumberOf(json[key]) : fallback;
}

Metrics MetricsOf(const nlohmann::json& json) {
  Metrics metrics;
  if (!json.is_object()) return metrics;
  for (const auto& [name, value] : json.items()) metrics.AddRecorded(name, NumberOf(value));
  return metrics;
}

std::vector<std::string> StringsOf(const nlohmann::json& json, const char* key) {
  std::vector<std::string> strings;
  if (!json.contains(key) || !json[key].is_array()) return strings;
  for (const auto& s : json[key]) {
    if (s.is_string()) strings.push_back(s.get<std::string>());
  }
  return strings;
}

std::vector<double> NumbersOf(const nlohmann::json& json, const char* key) {
  std::vector<double> numbers;
  if (!json.contains(key) || !json[key].is_array()) return numbers;
  for (const auto& u : json[key]) numbers.push_back(NumberOf(u));
  return numbers;
}

// An evaluation as {PREFIX_status, PREFIX_reason (when it failed),
// PREFIX_metrics} in `json`.
void PutEvaluation(const Evaluation& e, const std::string& prefix, nlohmann::json* json) {
  (*json)[prefix + "_status"] = ToString(e.status);
  if (!e.ok()) (*json)[prefix + "_reason"] = e.reason;
  (*json)[prefix + "_metrics"] = MetricsJson(e.metrics);
}

Evaluation EvaluationOf(const nlohmann::json& json, const std::string& prefix) {
  Evaluation e;
  e.status = StatusFromString(json.value(prefix + "_status", std::string("ok")));
  e.reason = json.value(prefix + "_reason", std::string());
  e.metrics = MetricsOf(json.value(prefix + "_metrics", nlohmann::json()));
  return e;
}

nlohmann::json DesignJson(const VerifiedDesign& d) {
  nlohmann::json inputs = nlohmann::json::object();
  for (const auto& [key, value] : d.inputs) inputs[key] = NumberJson(value);
  nlohmann::json difference = nlohmann::json::object();
  for (const auto& metric : SharedMetrics(d)) {
    difference[metric] =
        NumberJson(RelativeDifference(d.search.Get(metric), d.verify.metrics.Get(metric)));
  }
  nlohmann::json json = {
      {"role", d.role},
      {"round", d.round},
      {"point", d.point},
      {"inputs", inputs},
      {"search_metrics", MetricsJson(d.search)},
      {"evaluated", d.evaluated},
      {"relative_difference", difference},
      {"passed", d.passed},
      {"failure_reason", d.passed ? nlohmann::json() : nlohmann::json(d.failure_reason)},
      {"failures", d.failures},
      {"on_verified_front", d.on_verified_front},
      {"time_metrics", MetricsJson(d.time)},
      {"verified_duration_min", NumberJson(d.verified_duration_min)},
      {"contact_rate_per_min", NumberJson(d.contact_rate_per_min)},
      {"contact_rate_estimate_per_min", NumberJson(d.contact_rate_estimate_per_min)},
      {"contact_rate_estimate_std_error_per_min",
       NumberJson(d.contact_rate_estimate_std_error_per_min)}};
  PutEvaluation(d.verify, "verify", &json);
  if (d.paired) {
    nlohmann::json paired = nlohmann::json::object();
    PutEvaluation(d.paired_verify, "verify", &paired);
    PutEvaluation(d.paired_search, "search", &paired);
    json["paired"] = paired;
  }
  return json;
}

VerifiedDesign DesignOf(const nlohmann::json& json) {
  VerifiedDesign d;
  d.role = json.value("role", std::string());
  d.round = json.value("round", 0);
  d.point = NumbersOf(json, "point");
  if (json.contains("inputs") && json["inputs"].is_object()) {
    for (const auto& [key, value] : json["inputs"].items())
      d.inputs.emplace_back(key, NumberOf(value));
  }
  d.search = MetricsOf(json.value("search_metrics", nlohmann::json()));
  d.evaluated = json.value("evaluated", true);
  d.verify = EvaluationOf(json, "verify");
  if (json.contains("paired") && json["paired"].is_object()) {
    d.paired = true;
    d.paired_verify = EvaluationOf(json["paired"], "verify");
    d.paired_search = EvaluationOf(json["paired"], "search");
  }
  d.time = MetricsOf(json.value("time_metrics", nlohmann::json()));
  d.verified_duration_min = NumberAt(json, "verified_duration_min", 0.0);
  d.contact_rate_per_min = NumberAt(json, "contact_rate_per_min");
  d.contact_rate_estimate_per_min = NumberAt(json, "contact_rate_estimate_per_min");
  d.contact_rate_estimate_std_error_per_min =
      NumberAt(json, "contact_rate_estimate_std_error_per_min");
  d.passed = json.value("passed", false);
  if (json.contains("failure_reason") && json["failure_reason"].is_string())
    d.failure_reason = json["failure_reason"].get<std::string>();
  d.failures = StringsOf(json, "failures");
  if (!json.contains("passed")) {
    // A verification recorded before designs were judged: a run that
    // succeeded passes, a failed one fails with its reason.
    d.passed = d.evaluated && d.verify.ok();
    if (!d.passed) {
      d.failures = {d.evaluated ? "evaluation" : "not-evaluated"};
      d.failure_reason = d.evaluated ? d.verify.reason : "not evaluated";
    }
    d.time = d.verify.metrics;
  }
  d.on_verified_front = json.value("on_verified_front", false);
  return d;
}

nlohmann::json RoundJson(const RefinementRound& r) {
  nlohmann::json surfaces = nlohmann::json::array();
  for (const auto& s : r.surfaces) {
    surfaces.push_back({{"metric", s.metric},
                        {"samples", s.samples},
                        {"gamma", NumberJson(s.gamma)},
                        {"loo_rms", NumberJson(s.loo_rms)}});
  }
  return {{"round", r.round},
          {"search_evaluations", r.search_evaluations},
          {"search_replayed", r.search_replayed},
          {"verify_evaluations", r.verify_evaluations},
          {"verify_replayed", r.verify_replayed},
          {"paired_search_evaluations", r.paired_search_evaluations},
          {"designs", r.designs},
          {"passed", r.passed},
          {"search_hypervolume", NumberJson(r.search_hypervolume)},
          {"verified_hypervolume", NumberJson(r.verified_hypervolume)},
          {"relative_change", NumberJson(r.relative_change)},
          {"wall_time_s", r.wall_time_s},
          {"surfaces", surfaces}};
}

RefinementRound RoundOf(const nlohmann::json& json) {
  RefinementRound r;
  r.round = json.value("round", 0);
  r.search_evaluations = json.value("search_evaluations", 0L);
  r.search_replayed = json.value("search_replayed", 0L);
  r.verify_evaluations = json.value("verify_evaluations", 0L);
  r.verify_replayed = json.value("verify_replayed", 0L);
  r.paired_search_evaluations = json.value("paired_search_evaluations", 0L);
  r.designs = json.value("designs", 0L);
  r.passed = json.value("passed", 0L);
  r.search_hypervolume = NumberAt(json, "search_hypervolume");
  r.verified_hypervolume = NumberAt(json, "verified_hypervolume");
  r.relative_change = NumberAt(json, "relative_change");
  r.wall_time_s = NumberAt(json, "wall_time_s", 0.0);
  if (json.contains("surfaces") && json["surfaces"].is_array()) {
    for (const auto& s : json["surfaces"]) {
      r.surfaces.push_back({s.value("metric", std::string()), s.value("samples", 0L),
                            NumberAt(s, "gamma"), NumberAt(s, "loo_rms")});
    }
  }
  return r;
}

nlohmann::json RefinementJson(const Refinement& r) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& round : r.rounds) rounds.push_back(RoundJson(round));
  long search = 0, verify = 0, paired_search = 0;
  for (const auto& round : r.rounds) {
    search += round.search_evaluations;
    verify += round.verify_evaluations + round.verify_replayed;
    paired_search += round.paired_search_evaluations;
  }
  return {{"max_rounds", r.max_rounds},
          {"rounds_run", r.rounds.empty() ? 0 : r.rounds.back().round},
          {"converged", r.converged},
          {"termination", r.termination},
          {"wall_time_s", r.wall_time_s},
          {"search_evaluations", search},
          {"verify_evaluations", verify},
          {"paired_search_evaluations", paired_search},
          {"rounds", rounds}};
}

Refinement RefinementOf(const nlohmann::json& json) {
  Refinement r;
  r.max_rounds = json.value("max_rounds", 0);
  r.converged = json.value("converged", false);
  r.termination = json.value("termination", std::string());
  r.wall_time_s = NumberAt(json, "wall_time_s", 0.0);
  if (json.contains("rounds") && json["rounds"].is_array()) {
    for (const auto& round : json["rounds"]) r.rounds.push_back(RoundOf(round));
  }
  return r;
}

}  // namespace

double VerifiedDesign::Claim(const std::string& metric) const {
  if (const double* corrected = search.Find(optim::CorrectedMetricName(metric))) return *corrected;
  const double* plain = search.Find(metric);
  return plain ? *plain : kNoNumber;
}

double RelativeDifference(double search, double verify) {
  if (!std::isfinite(search) || !std::isfinite(verify)) return kNoNumber;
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
  nlohmann::json front = nlohmann::json::array();
  for (const auto& d : v.verified) {
    designs.push_back(DesignJson(d));
    if (d.on_verified_front) front.push_back(d.role);
  }
  nlohmann::json json = {{"model", v.model_file},
                         {"designs", v.designs},
                         {"search_model", v.search_model},
                         {"verify_model", v.verify_model},
                         {"skipped_keys", v.skipped_keys},
                         {"note", v.note},
                         {"paired_seeds", v.paired_seeds},
                         {"duration_min", v.duration_min},
                         {"realizations", v.realizations},
                         {"ride_tolerance", v.ride_tolerance},
                         {"ride_metrics", v.ride_metrics},
                         {"max_contact_rate_per_min", NumberJson(v.max_contact_rate_per_min)},
                         {"contact_limit_from", v.contact_limit_from},
                         {"objectives", v.objectives},
                         {"reference_point", v.reference_point},
                         {"verified_hypervolume", NumberJson(v.verified_hypervolume)},
                         {"evaluated", v.evaluated},
                         {"replayed", v.replayed},
                         {"failed", v.failed},
                         {"passed", v.passed},
                         {"verified_front", front},
                         {"verified", designs}};
  if (v.refined) json["refinement"] = RefinementJson(v.refinement);
  return json;
}

Verification VerificationFromJson(const nlohmann::json& json) {
  Verification v;
  if (!json.is_object()) return v;
  v.model_file = json.value("model", std::string());
  v.designs = json.value("designs", std::string());
  v.search_model = json.value("search_model", std::string());
  v.verify_model = json.value("verify_model", std::string());
  v.skipped_keys = StringsOf(json, "skipped_keys");
  v.note = json.value("note", std::string());
  v.paired_seeds = json.value("paired_seeds", false);
  v.duration_min = NumberAt(json, "duration_min", 0.0);
  v.realizations = json.value("realizations", 0L);
  v.ride_tolerance = NumberAt(json, "ride_tolerance", 0.05);
  v.ride_metrics = StringsOf(json, "ride_metrics");
  v.max_contact_rate_per_min = NumberAt(json, "max_contact_rate_per_min");
  v.contact_limit_from = json.value("contact_limit_from", std::string());
  v.objectives = StringsOf(json, "objectives");
  v.reference_point = NumbersOf(json, "reference_point");
  v.verified_hypervolume = NumberAt(json, "verified_hypervolume");
  v.evaluated = json.value("evaluated", 0L);
  v.replayed = json.value("replayed", 0L);
  v.failed = json.value("failed", 0L);
  v.passed = json.value("passed", 0L);
  if (json.contains("verified") && json["verified"].is_array()) {
    for (const auto& d : json["verified"]) {
      if (d.is_object()) v.verified.push_back(DesignOf(d));
    }
  }
  if (json.contains("refinement") && json["refinement"].is_object()) {
    v.refined = true;
    v.refinement = RefinementOf(json["refinement"]);
  }
  return v;
}

namespace {

// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string CsvNumber(const double* value) {
  if (value == nullptr || !std::isfinite(*value)) return "";
  std::ostringstream out;
  out << std::setprecision(17) << *value;
  return out.str();
}

}  // namespace

std::string VerificationCsv(const Verification& v) {
  std::vector<std::string> inputs, metrics;
  for (const auto& d : v.verified) {
    for (const auto& [key, value] : d.inputs) {
      if (std::find(inputs.begin(), inputs.end(), key) == inputs.end()) inputs.push_back(key);
    }
    for (const auto& metric : SharedMetrics(d)) {
      if (std::find(metrics.begin(), metrics.end(), metric) == metrics.end())
        metrics.push_back(metric);
    }
  }
  std::ostringstream csv;
  csv << "role,round,passed,on_verified_front,failure_reason,verified_duration_min,"
         "contact_rate_per_min,contact_rate_estimate_per_min,"
         "contact_rate_estimate_std_error_per_min";
  for (const auto& key : inputs) csv << "," << CsvField(key);
  for (const auto& m : metrics) csv << "," << CsvField("time:" + m);
  for (const auto& m : metrics) csv << "," << CsvField("search:" + m);
  csv << "\n";
  for (const auto& d : v.verified) {
    csv << CsvField(d.role) << "," << d.round << "," << (d.passed ? "true" : "false") << ","
        << (d.on_verified_front ? "true" : "false") << "," << CsvField(d.failure_reason) << ","
        << CsvNumber(&d.verified_duration_min) << "," << CsvNumber(&d.contact_rate_per_min) << ","
        << CsvNumber(&d.contact_rate_estimate_per_min) << ","
        << CsvNumber(&d.contact_rate_estimate_std_error_per_min);
    for (const auto& key : inputs) {
      const double* value = nullptr;
      for (const auto& [k, x] : d.inputs) {
        if (k == key) value = &x;
      }
      csv << "," << CsvNumber(value);
    }
    for (const auto& m : metrics) csv << "," << CsvNumber(d.time.Find(m));
    for (const auto& m : metrics) {
      const double claim = d.Claim(m);
      csv << "," << CsvNumber(&claim);
    }
    csv << "\n";
  }
  return csv.str();
}

void VerificationResult::AddJson(nlohmann::json& document) const {
  document["verification"] = ToJson(verification);
}

void VerificationResult::WriteSummaryText(std::ostream& out) const {
  WriteVerificationText(verification, out);
}

void VerificationResult::WriteFiles(
    const StudyResult& result, const std::string& /*command*/,
    const std::function<void(const std::string&, const std::string&)>& write) const {
  write(result.name + "-verified.csv", VerificationCsv(verification));
}

const Verification* VerificationOf(const StudyResult& result) {
  const auto* verified = dynamic_cast<const VerificationResult*>(result.kind_result.get());
  return verified == nullptr ? nullptr : &verified->verification;
}

void SetVerification(StudyResult* result, Verification verification) {
  result->kind_result = std::make_shared<VerificationResult>(std::move(verification));
}

}  // namespace railopt::runner
