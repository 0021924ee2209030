// Reading a study's [verify] table (include/railopt/runner/design/verify_study.h): every key
// checked against both models before anything runs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include <railopt/core/format.h>
#include <railopt/runner/design/verify_study.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

constexpr const char* kVerify = "verify.";

// The verify model must have every design variable, with its bounds valid.
void CheckVariables(const std::string& path, const toml::node& where, const VerifySpec& spec,
                    const DesignStudy& design, const ParameterSchema& schema) {
  const std::string& file = spec.model_study.path;
  for (const auto& v : design.space.variables()) {
    if (schema.Find(v.key) == nullptr) {
      throw UserError(Where(path, where), "verify.model",
                      "verify model " + file + " (model " + spec.model_study.model_name +
                          ") has no key '" + v.key + "', a design variable of this study");
    }
  }
  try {
    design.space.Validate(schema);
  } catch (const UserError& error) {
    throw UserError(Where(path, where), "verify.model",
                    "verify model " + file + ": " + std::string(error.what()));
  }
}

// The design study's set and --set that the verify model knows; the others
// are listed in spec->skipped_keys.
void FilterSet(const DesignStudy& design, const ParameterSchema& schema, VerifySpec* spec) {
  for (const auto& assignment : design.set) {
    if (schema.Find(assignment.key) != nullptr) {
      spec->set.push_back(assignment);
    } else if (std::find(spec->skipped_keys.begin(), spec->skipped_keys.end(), assignment.key) ==
               spec->skipped_keys.end()) {
      spec->skipped_keys.push_back(assignment.key);
    }
  }
}

bool VerifyFlag(const std::string& path, const toml::table& table, const std::string& key,
                bool fallback) {
  const toml::node* node = table.get(key);
  if (node == nullptr) return fallback;
  if (!node->is_boolean())
    throw UserError(Where(path, *node), kVerify + key, "expected true or false");
  return *node->value<bool>();
}

std::vector<std::string> MetricList(const std::string& path, const toml::table& table,
                                    const std::string& key) {
  std::vector<std::string> names;
  const toml::node* node = table.get(key);
  const auto* array = node ? node->as_array() : nullptr;
  if (node != nullptr && (array == nullptr || array->empty()))
    throw UserError(Where(path, *node), kVerify + key, "expected a non-empty array of metrics");
  if (array == nullptr) return names;
  for (const auto& entry : *array) {
    const auto* text = entry.as_string();
    if (text == nullptr)
      throw UserError(Where(path, entry), kVerify + key, "expected metric names");
    names.push_back(text->get());
  }
  return names;
}

// The English ordinal suffix of n: 1st, 2nd, 3rd, 4th, 11th, 21st.
std::string OrdinalSuffix(size_t n) {
  if (n % 100 >= 11 && n % 100 <= 13) return "th";
  switch (n % 10) {
    case 1:
      return "st";
    case 2:
      return "nd";
    case 3:
      return "rd";
    default:
      return "th";
  }
}

void ParseDesigns(const std::string& path, const toml::table& table, bool has_front,
                  VerifySpec* spec) {
  spec->designs_text = GetString(path, table, "designs", kVerify, false, "best");
  const std::string& text = spec->designs_text;
  static const std::regex every_nth("every-([0-9]{1,6})(st|nd|rd|th)");
  std::smatch match;
  if (std::regex_match(text, match, every_nth)) {
    const size_t n = std::stoul(match[1].str());
    if (n < 1 || match[2].str() != OrdinalSuffix(n)) {
      throw UserError(Where(path, *table.get("designs")), "verify.designs",
                      "expected \"every-Nth\" with N >= 1 spelled as an ordinal (\"every-" +
                          std::to_string(std::max<size_t>(n, 1)) +
                          OrdinalSuffix(std::max<size_t>(n, 1)) + "\"), got \"" + text + "\"");
    }
    spec->designs = VerifySpec::Designs::kEveryNth;
    spec->every = n;
  } else if (text == "best" || text == "knee" || text == "front") {
    spec->designs = text == "best"   ? VerifySpec::Designs::kBest
                    : text == "knee" ? VerifySpec::Designs::kKnee
                                     : VerifySpec::Designs::kFront;
  } else {
    throw UserError(Where(path, *table.get("designs")), "verify.designs",
                    "expected \"best\", \"knee\", \"front\" or \"every-Nth\" (e.g. \"every-5th\", "
                    "\"every-2nd\"), got \"" +
                        text + "\"");
  }
  if (spec->designs == VerifySpec::Designs::kKnee && !has_front) {
    throw UserError(Where(path, *table.get("designs")), "verify.designs",
                    "\"knee\" is the knee of a Pareto front; an optimize study has one optimum "
                    "(use \"best\")");
  }
}

// verify.duration_min: the realizations of the verify model's track record
// that give it, each realization's statistics lasting sim.duration - warmup.
void ParseRecord(const std::string& path, const toml::table& table, const ParameterSchema& schema,
                 VerifySpec* spec) {
  const toml::node* given = table.get("duration_min");
  const double minutes = GetNumber(path, table, "duration_min", kVerify, false, 10.0);
  if (given && !(minutes > 0.0 && std::isfinite(minutes)))
    throw UserError(Where(path, *given), "verify.duration_min", "must be > 0 minutes");
  const bool has_record = schema.Find(TrackRecordKeys::kRealizations) &&
                          schema.Find(TrackRecordKeys::kDuration) &&
                          schema.Find(TrackRecordKeys::kWarmup);
  if (!has_record) {
    if (given) {
      throw UserError(Where(path, *given), "verify.duration_min",
                      "verify model " + spec->model_study.model_name +
                          " has no track record (keys " + TrackRecordKeys::kRealizations + ", " +
                          TrackRecordKeys::kDuration + ", " + TrackRecordKeys::kWarmup + ")");
    }
    return;
  }
  const ResolvedModel resolved = Resolve(spec->model_study, spec->set);
  const double seconds = resolved.parameters.Real(TrackRecordKeys::kDuration) -
                         resolved.parameters.Real(TrackRecordKeys::kWarmup);
  if (!(seconds > 0.0)) return;  // the verify model's own check names the key when it runs
  spec->duration_min = minutes;
  spec->rules.minutes_per_realization = seconds / 60.0;
  // The fewest whole realizations that reach the duration (two at least: a
  // standard error needs two). 1e-9 absorbs the rounding of an exact multiple.
  spec->rules.realizations =
      std::max<long>(2, static_cast<long>(std::ceil(minutes * 60.0 / seconds - 1e-9)));
  spec->set.push_back({TrackRecordKeys::kRealizations,
                       static_cast<std::int64_t>(spec->rules.realizations),
                       given ? Where(path, *given) : Where(path, table)});
}

void ParsePaired(const std::string& path, const toml::table& table, const DesignStudy& design,
                 const ParameterSchema& verify_schema, const ParameterSchema& search_schema,
                 VerifySpec* spec) {
  spec->rules.paired_seeds = VerifyFlag(path, table, "paired_seeds", false);
  const toml::node* set = table.get("paired_set");
  if (set != nullptr && !spec->rules.paired_seeds)
    throw UserError(Where(path, *set), "verify.paired_set", "needs paired_seeds = true");
  if (!spec->rules.paired_seeds) return;
  const toml::node& where = set ? *set : *table.get("paired_seeds");
  spec->paired_set = set ? InlineAssignments(path, *set, "verify.paired_set")
                         : std::vector<Assignment>{
                               {"actuator.dynamics", std::string("ideal"), Where(path, where)}};
  const std::string key = set ? "verify.paired_set" : "verify.paired_seeds";
  for (const auto& a : spec->paired_set) {
    using Model = std::pair<const ParameterSchema*, const std::string*>;
    for (const auto& [schema, model] : {Model{&verify_schema, &spec->model_study.model_name},
                                        Model{&search_schema, &design.model_study.model_name}}) {
      if (schema->Find(a.key) == nullptr) {
        throw UserError(
            Where(path, where), key,
            "the paired reference sets '" + a.key + "', a key model " + *model + " does not have");
      }
    }
  }
  std::vector<Assignment> verify_set = spec->set, search_set = design.set;
  verify_set.insert(verify_set.end(), spec->paired_set.begin(), spec->paired_set.end());
  search_set.insert(search_set.end(), spec->paired_set.begin(), spec->paired_set.end());
  Resolve(spec->model_study, verify_set);  // the values, checked before anything runs
  Resolve(design.model_study, search_set);
}

bool Reports(const std::vector<std::string>& names, const std::string& metric) {
  return std::find(names.begin(), names.end(), metric) != names.end();
}

void ParseRideAndContacts(const std::string& path, const toml::table& table,
                          const DesignStudy& design, const std::vector<std::string>& verify_metrics,
                          const std::vector<std::string>& search_metrics, VerifySpec* spec) {
  VerifyRules& rules = spec->rules;
  rules.ride_tolerance = GetNumber(path, table, "ride_tolerance", kVerify, false, 0.05);
  if (!(rules.ride_tolerance >= 0.0 && std::isfinite(rules.ride_tolerance)))
    throw UserError(Where(path, *table.get("ride_tolerance")), "verify.ride_tolerance",
                    "must be >= 0 (a fraction: 0.05 is 5 %)");
  rules.ride_metrics = MetricList(path, table, "ride_metrics");
  if (rules.ride_metrics.empty()) {
    if (!design.objectives.empty()) rules.ride_metrics = {design.objectives.front()};
    if (design.objectives.empty() && !design.terms.empty())
      rules.ride_metrics = {design.terms.front().metric};
  }
  for (const auto& metric : rules.ride_metrics) {
    if (!Reports(verify_metrics, metric) || !Reports(search_metrics, metric)) {
      const toml::node* node = table.get("ride_metrics");
      throw UserError(node ? Where(path, *node) : Where(path, table), "verify.ride_metrics",
                      "ride metric '" + metric + "' is not reported by both models (" +
                          design.model_study.model_name + ", " + spec->model_study.model_name +
                          ")" + (node ? "" : "; name the ride metrics both report"));
    }
  }
  const toml::node* limit = table.get("max_contact_rate_per_min");
  const bool counts = Reports(verify_metrics, TrackRecordKeys::kContacts) &&
                      spec->rules.minutes_per_realization > 0.0;
  if (limit != nullptr) {
    rules.max_contact_rate_per_min =
        GetNumber(path, table, "max_contact_rate_per_min", kVerify, true);
    if (!(rules.max_contact_rate_per_min >= 0.0))
      throw UserError(Where(path, *limit), "verify.max_contact_rate_per_min", "must be >= 0");
    if (!counts)
      throw UserError(Where(path, *limit), "verify.max_contact_rate_per_min",
                      "verify model " + spec->model_study.model_name +
                          " does not count bump-stop contacts over a track record");
    rules.contact_limit_from = "verify.max_contact_rate_per_min";
    return;
  }
  for (const auto& c : design.constraints) {
    if (c.metric == TrackRecordKeys::kContactRateMetric &&
        c.sense == optim::MetricConstraint::Sense::kMax && counts) {
      rules.max_contact_rate_per_min = c.bound;
      rules.contact_limit_from =
          std::string("the study's constraint ") + c.metric + " <= " + ReportNumber(c.bound, 6);
    }
  }
}

// The ride metrics are computed by both models as the study configures them
// (the verify model with the record's realizations).
void RequireComputedRideMetrics(const std::string& path, const toml::table& table,
                                const ResolvedModel& search, const ResolvedModel& verify,
                                const VerifyRules& rules) {
  const toml::node* node = table.get("ride_metrics");
  const SourceLocation where = node ? Where(path, *node) : Where(path, table);
  for (const auto& metric : rules.ride_metrics) {
    for (const ResolvedModel* model : {&search, &verify}) {
      RequireComputedMetric(*model->model, model->parameters, metric, "[verify] ride metric", where,
                            "verify.ride_metrics", "model " + std::string(model->model->name()));
    }
  }
}

// The verify model's metrics its configuration computes: those a refinement
// can correct.
std::vector<std::string> ComputedMetrics(const ResolvedModel& resolved) {
  std::vector<std::string> names;
  for (const auto& name : resolved.model->metric_names()) {
    if (resolved.model->ComputesMetric(resolved.parameters, name, nullptr)) names.push_back(name);
  }
  return names;
}

}  // namespace

namespace {

void ParseRefine(const std::string& path, const toml::table& table, const DesignStudy& design,
                 bool has_front, const std::vector<std::string>& verify_metrics, VerifySpec* spec) {
  spec->refine = VerifyFlag(path, table, "refine", false);
  for (const char* key : {"refine_rounds", "refine_evaluations"}) {
    if (table.get(key) != nullptr && !spec->refine)
      throw UserError(Where(path, *table.get(key)), kVerify + std::string(key),
                      "needs refine = true");
  }
  if (!spec->refine) return;
  const toml::node& where = *table.get("refine");
  if (!has_front) {
    throw UserError(Where(path, where), "verify.refine",
                    "refinement re-runs the search of a pareto study, whose verified front it "
                    "follows; an optimize study has one optimum");
  }
  if (spec->reference_point.empty()) {
    throw UserError(Where(path, where), "verify.refine",
                    "refinement stops when the verified front's hypervolume settles: it needs "
                    "[objectives] reference_point");
  }
  spec->refine_rounds =
      static_cast<int>(GetInteger(path, table, "refine_rounds", kVerify, false, 3));
  if (spec->refine_rounds < 1 || spec->refine_rounds > 50)
    throw UserError(Where(path, *table.get("refine_rounds")), "verify.refine_rounds",
                    "must be 1 to 50 rounds");
  spec->refine_evaluations = GetInteger(path, table, "refine_evaluations", kVerify, false, 0);
  const toml::node* evaluations = table.get("refine_evaluations");
  if (evaluations && spec->refine_evaluations < 1)
    throw UserError(Where(path, *evaluations), "verify.refine_evaluations", "must be >= 1");
  spec->refine_where = evaluations ? Where(path, *evaluations) : Where(path, where);
  for (const auto& metric : design.objectives) {
    if (Reports(verify_metrics, metric)) spec->corrected.push_back({metric, 0.0});
  }
  for (const auto& c : design.constraints) {
    if (!Reports(verify_metrics, c.metric)) continue;
    auto same = std::find_if(spec->corrected.begin(), spec->corrected.end(),
                             [&](const CorrectedMetric& m) { return m.metric == c.metric; });
    const bool upper = c.sense == optim::MetricConstraint::Sense::kMax && c.bound > 0.0;
    if (same == spec->corrected.end()) {
      spec->corrected.push_back({c.metric, upper ? 0.1 * c.bound : 0.0});
    } else if (!upper) {
      same->floor = 0.0;  // every sample: an objective, or bounded from below too
    } else if (same->floor > 0.0) {
      same->floor = std::min(same->floor, 0.1 * c.bound);
    }
  }
}

// The verify model study, found relative to the study file.
void LoadVerifyModel(const std::string& path, const toml::table& table, VerifySpec* spec) {
  spec->model_file = GetString(path, table, "model", kVerify, true);
  const std::string model_path = RelativeTo(path, spec->model_file);
  std::error_code error;
  if (!std::filesystem::is_regular_file(model_path, error)) {
    throw UserError(Where(path, *table.get("model")), "verify.model",
                    "model study not found: " + model_path);
  }
  spec->model_study = LoadModelStudy(model_path);
}

}  // namespace

std::optional<VerifySpec> ParseVerify(const std::string& path, const toml::table& root,
                                      const DesignStudy& design, bool has_front,
                                      const std::vector<double>& reference_point) {
  const toml::node* node = root.get("verify");
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) throw UserError(Where(path, *node), "verify", "expected a [verify] table");
  CheckKeys(path, *table, kVerify,
            {"model", "designs", "paired_seeds", "paired_set", "duration_min", "ride_tolerance",
             "ride_metrics", "max_contact_rate_per_min", "refine", "refine_rounds",
             "refine_evaluations"});
  VerifySpec spec;
  ParseDesigns(path, *table, has_front, &spec);
  LoadVerifyModel(path, *table, &spec);
  spec.objectives = design.objectives;
  spec.reference_point = reference_point;
  spec.rules.verify_model = spec.model_study.model_name;
  const ResolvedModel plain = Resolve(spec.model_study, {});
  const ParameterSchema& schema = plain.model->schema();
  CheckVariables(path, *table->get("model"), spec, design, schema);
  FilterSet(design, schema, &spec);
  Resolve(spec.model_study, spec.set);  // the values, checked before anything runs
  ParseRecord(path, *table, schema, &spec);
  const ResolvedModel search = Resolve(design.model_study, design.set);
  const std::vector<std::string> verify_metrics = plain.model->metric_names();
  ParsePaired(path, *table, design, schema, search.model->schema(), &spec);
  ParseRideAndContacts(path, *table, design, verify_metrics, search.model->metric_names(), &spec);
  const ResolvedModel verify = Resolve(spec.model_study, spec.set);
  RequireComputedRideMetrics(path, *table, search, verify, spec.rules);
  ParseRefine(path, *table, design, has_front, ComputedMetrics(verify), &spec);
  return spec;
}

void RejectVerify(const std::string& path, const toml::table& root, std::string_view kind) {
  if (const toml::node* node = root.get("verify")) {
    throw UserError(Where(path, *node), "verify",
                    "[verify] checks the designs an optimize or pareto study found; a " +
                        std::string(kind) + " study has none");
  }
}

}  // namespace railopt::runner
