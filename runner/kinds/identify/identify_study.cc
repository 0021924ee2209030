#include <railopt/runner/kinds/identify/identify_study.h>
#include <railopt/runner/study/output.h>

#include <toml++/toml.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "identify_multistart.h"
#include "identify_study_data.h"
#include <railopt/identify/identify.h>
#include <railopt/model/model_registry.h>
#include <railopt/model/spectral.h>
#include <railopt/runner/data/welch_section.h>
#include <railopt/runner/design/verify_study.h>
#include <railopt/runner/kinds/ride_test/ride_test_study.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>
#include <railopt/signal/csv.h>
#include <railopt/signal/measured_psd.h>

namespace railopt::runner {
namespace {

// The model the study's model study names, which must offer output spectra.
std::unique_ptr<Model> SpectralModelOf(const std::string& path, const toml::table& study,
                                       const ModelStudy& model_study) {
  const SourceLocation where = Where(path, *study.get("model"));
  std::unique_ptr<Model> model = MakeModel(model_study.model_name);
  if (model == nullptr) {
    std::string names;
    for (const auto& name : ModelNames()) names += (names.empty() ? "" : ", ") + name;
    throw UserError(where, "study.model",
                    "unknown model '" + model_study.model_name + "' (known: " + names + ")");
  }
  if (model->spectral() == nullptr) {
    throw UserError(where, "study.model",
                    "an identify study fits a model's output PSDs; the model study names '" +
                        model_study.model_name + "', which has none");
  }
  return model;
}

identify_detail::Band ParseBand(const std::string& path, const toml::table& fit) {
  identify_detail::Band result;
  result.node = fit.get("band_hz");
  if (result.node == nullptr)
    throw UserError(Where(path, fit), "fit.band_hz", "missing key (e.g. [0.3, 10.0])");
  const auto* band = result.node->as_array();
  const bool ok =
      band != nullptr && band->size() == 2 && (*band)[0].is_number() && (*band)[1].is_number();
  if (ok) {
    result.lo = (*band)[0].value<double>().value_or(0.0);
    result.hi = (*band)[1].value<double>().value_or(0.0);
  }
  if (!ok || !(result.lo >= 0.0) || !(result.hi > result.lo) || !std::isfinite(result.hi)) {
    throw UserError(Where(path, *result.node), "fit.band_hz",
                    "expected [low, high] in Hz with 0 <= low < high");
  }
  return result;
}

// The choice keys of [fit]: cost, loss, derivatives, bin_correlation.
void ParseFitChoices(const std::string& path, const toml::table& fit,
                     identify::IdentifyOptions* fit_options) {
  fit_options->cost =
      GetChoice<identify::SpectralCost>(path, fit, "cost", "fit.", "log-spectral",
                                        {{"log-spectral", identify::SpectralCost::kLogSpectral},
                                         {"whittle", identify::SpectralCost::kWhittle}});
  fit_options->loss = GetChoice<identify::RobustLoss>(path, fit, "loss", "fit.", "none",
                                                      {{"none", identify::RobustLoss::kNone},
                                                       {"huber", identify::RobustLoss::kHuber},
                                                       {"cauchy", identify::RobustLoss::kCauchy}});
  fit_options->derivatives = GetChoice<identify::Derivatives>(
      path, fit, "derivatives", "fit.", "central",
      {{"central", identify::Derivatives::kCentral}, {"ridders", identify::Derivatives::kRidders}});
  fit_options->bin_correlation = GetChoice<identify::BinCorrelation>(
      path, fit, "bin_correlation", "fit.", "hann",
      {{"hann", identify::BinCorrelation::kHann}, {"none", identify::BinCorrelation::kNone}});
}

// The options of [fit] (band_hz aside), checked.
identify::IdentifyOptions ParseFitOptions(const std::string& path, const toml::table& fit,
                                          const RunOptions& options) {
  identify::IdentifyOptions fit_options;
  ParseFitChoices(path, fit, &fit_options);
  fit_options.loss_scale =
      GetNumber(path, fit, "loss_scale", "fit.", false, fit_options.loss_scale);
  fit_options.max_iterations = static_cast<int>(
      GetInteger(path, fit, "max_iterations", "fit.", false, fit_options.max_iterations));
  fit_options.relative_step =
      GetNumber(path, fit, "relative_step", "fit.", false, fit_options.relative_step);
  fit_options.confidence_level =
      GetNumber(path, fit, "confidence_level", "fit.", false, fit_options.confidence_level);
  fit_options.correlation_warning =
      GetNumber(path, fit, "correlation_warning", "fit.", false, fit_options.correlation_warning);
  fit_options.condition_warning =
      GetNumber(path, fit, "condition_warning", "fit.", false, fit_options.condition_warning);
  if (const toml::node* flag = fit.get("channel_correlation")) {
    const auto value = flag->value<bool>();
    if (!value)
      throw UserError(Where(path, *flag), "fit.channel_correlation", "expected true or false");
    fit_options.channel_correlation = *value;
  }
  fit_options.threads = options.threads > 0 ? options.threads : 1;
  std::string error;
  if (!fit_options.IsValid(&error)) throw UserError(Where(path, fit), "fit", error);
  return fit_options;
}

// scale = "log" | "linear" (default log for lower > 0) of a parameter entry.
void ParseScale(const std::string& path, const toml::table& entry, const std::string& context,
                identify::FitParameter* p) {
  const std::string scale =
      GetString(path, entry, "scale", context, false, p->lower > 0.0 ? "log" : "linear");
  if (scale == "log") {
    p->log_scale = true;
    if (!(p->lower > 0.0)) {
      throw UserError(Where(path, *entry.get("lower")), context + "lower",
                      "a log-scaled parameter needs lower > 0");
    }
  } else if (scale == "linear") {
    p->log_scale = false;
  } else {
    throw UserError(Where(path, *entry.get("scale")), context + "scale",
                    "expected \"log\" or \"linear\", got \"" + scale + "\"");
  }
}

// One [[parameters]] entry, checked against the model schema of `base` (whose
// value is the default initial value).
identify::FitParameter ReadParameter(const std::string& path, const toml::table& entry,
                                     const std::string& context, const ParameterSet& base) {
  CheckKeys(path, entry, context, {"key", "lower", "upper", "initial", "scale"});
  identify::FitParameter p;
  p.key = GetString(path, entry, "key", context, true);
  p.where = Where(path, *entry.get("key"));
  p.lower = GetNumber(path, entry, "lower", context, true);
  p.upper = GetNumber(path, entry, "upper", context, true);
  const ParameterSpec* spec = base.schema().Find(p.key);
  if (spec == nullptr) {
    throw UserError(p.where, context + "key", "the model has no parameter '" + p.key + "'");
  }
  if (spec->kind != ParameterSpec::Kind::kReal) {
    throw UserError(p.where, context + "key",
                    "'" + p.key + "' is not a real parameter; only those can be fitted");
  }
  p.initial = GetNumber(path, entry, "initial", context, false, base.Real(p.key));
  ParseScale(path, entry, context, &p);
  if (!(p.lower < p.upper)) {
    throw UserError(Where(path, *entry.get("upper")), context + "upper", "upper must be > lower");
  }
  for (const char* bound : {"lower", "upper"}) {
    const double value = std::string(bound) == "lower" ? p.lower : p.upper;
    const std::string problem = spec->Check(value);
    if (!problem.empty()) throw UserError(Where(path, *entry.get(bound)), context + bound, problem);
  }
  if (!(p.initial >= p.lower && p.initial <= p.upper)) {
    const toml::node* node = entry.get("initial");
    throw UserError(node ? Where(path, *node) : p.where, context + "initial",
                    "initial value " + std::to_string(p.initial) + " outside [lower, upper] = [" +
                        std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]");
  }
  return p;
}

std::vector<identify::FitParameter> ReadParameters(const std::string& path, const toml::table& root,
                                                   const ParameterSet& base) {
  const auto* list = root["parameters"].as_array();
  if (list == nullptr || list->empty()) {
    throw UserError(SourceLocation{path, 0}, "parameters",
                    "an identify study needs [[parameters]]");
  }
  std::vector<identify::FitParameter> parameters;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string context = "parameters[" + std::to_string(i) + "].";
    const auto* entry = (*list)[i].as_table();
    if (entry == nullptr) throw UserError(Where(path, (*list)[i]), context, "expected a table");
    parameters.push_back(ReadParameter(path, *entry, context, base));
  }
  return parameters;
}

// The case "fit": the fitted values as inputs; standard errors, intervals, fit
// statistics and correlations as metrics; a table per channel of each run.
CaseResult FitCase(const identify::IdentifySummary& summary, const std::string& model_name) {
  CaseResult c;
  c.name = "fit";
  c.model_name = model_name;
  c.wall_time_s = summary.wall_time_s;
  for (const auto& p : summary.parameters) c.inputs.emplace_back(p.key, p.value);
  Metrics& metrics = c.evaluation.metrics;
  for (const auto& p : summary.parameters) {
    metrics.Add(p.key + ".std_error", p.std_error);
    metrics.Add(p.key + ".ci_lower", p.interval_lower);
    metrics.Add(p.key + ".ci_upper", p.interval_upper);
  }
  metrics.Add("final_cost", summary.final_cost);
  metrics.Add("initial_cost", summary.initial_cost);
  metrics.Add("iterations", summary.iterations);
  metrics.Add("model_evaluations", summary.model_evaluations);
  metrics.Add("residuals", summary.residuals);
  metrics.Add("reduced_chi_square", summary.reduced_chi_square);
  metrics.Add("condition_number", summary.condition_number);
  for (size_t i = 0; i < summary.parameters.size(); ++i) {
    for (size_t j = i + 1; j < summary.parameters.size(); ++j) {
      const double value =
          summary.correlation.size() > 0
              ? summary.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j))
              : std::nan("");
      metrics.Add("corr." + summary.parameters[i].key + "." + summary.parameters[j].key, value);
    }
  }
  for (const auto& ch : summary.channels) {
    Table table;
    table.name = "fit_" + ch.run + "_" + ch.channel;
    table.columns = {"frequency_hz",   "measured",       "fitted",
                     "measured_lower", "measured_upper", "residual"};
    table.data = {ch.frequency_hz,   ch.measured,       ch.fitted,
                  ch.measured_lower, ch.measured_upper, ch.residual};
    c.evaluation.tables.push_back(std::move(table));
  }
  return c;
}

// The study's JSON summary: the fit's settings, outcome, warnings and runs.
nlohmann::json FitSummary(const identify::IdentifySummary& summary,
                          const std::vector<identify::FitRun>& runs,
                          const identify::IdentifyOptions& fit_options) {
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& w : summary.warnings) warnings.push_back(w);
  nlohmann::json runs_json = nlohmann::json::array();
  for (size_t r = 0; r < runs.size(); ++r) {
    runs_json.push_back(
        {{"name", runs[r].name},
         {"file", runs[r].source},
         {"bins", runs[r].frequency_hz.size()},
         {"edof", runs[r].edof},
         {"channel_residual_correlation",
          r < summary.channel_correlation.size() ? summary.channel_correlation[r] : 0.0}});
  }
  return {{"cost", identify::ToString(fit_options.cost)},
          {"loss", identify::ToString(fit_options.loss)},
          {"derivatives", identify::ToString(fit_options.derivatives)},
          {"bin_correlation", identify::ToString(fit_options.bin_correlation)},
          {"confidence_level", fit_options.confidence_level},
          {"converged", summary.converged},
          {"covariance_ok", summary.covariance_ok},
          {"termination", summary.termination},
          {"warnings", warnings},
          {"runs", runs_json},
          {"fit_wall_time_s", summary.wall_time_s}};
}

// fit.starts (>= 1; 1: the single fit from the initial values) and fit.seed.
struct MultiStart {
  size_t count = 1;
  std::uint64_t seed = 1;
};
MultiStart ParseMultiStart(const std::string& path, const toml::table& fit) {
  MultiStart m;
  const std::int64_t count = GetInteger(path, fit, "starts", "fit.", false, 1);
  if (count < 1 || count > 1000)
    throw UserError(Where(path, *fit.get("starts")), "fit.starts", "must be in [1, 1000]");
  const std::int64_t seed = GetInteger(path, fit, "seed", "fit.", false, 1);
  if (seed < 0) throw UserError(Where(path, *fit.get("seed")), "fit.seed", "must be >= 0");
  m.count = static_cast<size_t>(count);
  m.seed = static_cast<std::uint64_t>(seed);
  return m;
}

// Every start: where it began, its final cost, whether it converged.
nlohmann::json StartsJson(const MultiStartResult& result,
                          const std::vector<identify::FitParameter>& parameters) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t s = 0; s < result.starts.size(); ++s) {
    const StartOutcome& o = result.starts[s];
    nlohmann::json initial = nlohmann::json::object();
    for (size_t i = 0; i < parameters.size(); ++i) initial[parameters[i].key] = o.initial[i];
    nlohmann::json entry = {
        {"initial", initial},
        {"final_cost",
         std::isfinite(o.final_cost) ? nlohmann::json(o.final_cost) : nlohmann::json(nullptr)},
        {"iterations", o.iterations},
        {"converged", o.converged},
        {"best", s == result.best_start}};
    if (!o.failure.empty()) entry["failure"] = o.failure;
    list.push_back(std::move(entry));
  }
  return list;
}

// A checked identify study: everything the fit needs, read before it starts.
struct IdentifySetup {
  std::string name, title;
  std::unique_ptr<Model> model;  // offers spectra
  identify::IdentifyOptions fit_options;
  std::vector<identify_detail::PlannedRun> planned;  // keeps the runs' schemas alive
  std::vector<identify::FitRun> runs;
  std::vector<identify::FitParameter> parameters;
  MultiStart multi;
};

IdentifySetup SetUpIdentify(const std::string& path, const RunOptions& options) {
  const toml::table root = ParseStudyRoot(ReadStudySource(path), options);
  RejectVerify(path, root, "identify");
  CheckKeys(path, root, "", {"study", "data", "parameters", "fit", "welch"});
  const auto* study = root["study"].as_table();
  if (study == nullptr) throw UserError(SourceLocation{path, 1}, "study", "missing [study] table");
  CheckKeys(path, *study, "study.", {"kind", "model", "name", "description", "set"});
  const ModelStudy model_study =
      LoadModelStudy(RelativeTo(path, GetString(path, *study, "model", "study.", true)));
  IdentifySetup setup;
  setup.model = SpectralModelOf(path, *study, model_study);
  std::vector<Assignment> common;
  if (const toml::node* set = study->get("set"))
    common = InlineAssignments(path, *set, "study.set");

  const auto* fit = root["fit"].as_table();
  if (fit == nullptr) throw UserError(SourceLocation{path, 0}, "fit", "missing [fit] table");
  CheckKeys(path, *fit, "fit.",
            {"band_hz", "cost", "loss", "loss_scale", "max_iterations", "derivatives",
             "relative_step", "bin_correlation", "channel_correlation", "confidence_level",
             "correlation_warning", "condition_warning", "starts", "seed"});
  const identify_detail::Band band = ParseBand(path, *fit);
  setup.fit_options = ParseFitOptions(path, *fit, options);

  const signal::WelchOptions welch = ParseWelchSection(path, root["welch"].as_table());
  const identify_detail::DataContext data{path, model_study, *setup.model, common,
                                          band, options,     welch};
  setup.planned = ReadRuns(data, root);
  for (const auto& p : setup.planned) setup.runs.push_back(p.run);
  setup.parameters = ReadParameters(path, root, setup.runs.front().base);
  setup.multi = ParseMultiStart(path, *fit);
  setup.name =
      GetString(path, *study, "name", "study.", false, std::filesystem::path(path).stem().string());
  setup.title = GetString(path, *study, "description", "study.", false);
  return setup;
}

}  // namespace

void CheckIdentifyStudy(const std::string& path, const RunOptions& options) {
  (void)SetUpIdentify(path, options);
}

StudyResult RunIdentify(const std::string& path, const RunOptions& options) {
  const IdentifySetup setup = SetUpIdentify(path, options);
  const SpectralModel& spectral = *setup.model->spectral();
  std::optional<MultiStartResult> starts;
  if (setup.multi.count > 1) {
    starts = IdentifyMultiStart(spectral, setup.runs, setup.parameters, setup.fit_options,
                                setup.multi.count, setup.multi.seed);
  }
  const identify::IdentifySummary summary =
      starts ? starts->best
             : identify::Identify(spectral, setup.runs, setup.parameters, setup.fit_options);
  if (options.show_progress) PrintProgress(summary.FullReport());

  StudyResult result;
  result.path = path;
  result.name = setup.name;
  result.title = setup.title;
  result.cases.push_back(FitCase(summary, std::string(setup.model->name())));
  result.summary = FitSummary(summary, setup.runs, setup.fit_options);
  if (starts) (*result.summary)["starts"] = StartsJson(*starts, setup.parameters);
  result.goal_met = summary.converged;
  return result;
}

}  // namespace railopt::runner
