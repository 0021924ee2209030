#include "runner/identify_study.h"

#include <toml++/toml.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "identify/identify.h"
#include "model/spectral.h"
#include "runner/model_registry.h"
#include "runner/toml_util.h"
#include "signal/csv.h"
#include "signal/measured_psd.h"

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

identify::SpectralCost ParseCost(const std::string& path, const toml::table& fit) {
  return GetChoice<identify::SpectralCost>(path, fit, "cost", "fit.", "log-spectral",
                                           {{"log-spectral", identify::SpectralCost::kLogSpectral},
                                            {"whittle", identify::SpectralCost::kWhittle}});
}

struct PlannedRun {
  ResolvedModel resolved;  // owns the schema the run's ParameterSet points to
  identify::FitRun run;
};

}  // namespace

StudyResult RunIdentify(const std::string& path, const RunOptions& options) {
  const toml::table root = ParseTomlFile(path);
  CheckKeys(path, root, "", {"study", "data", "parameters", "fit"});
  const auto* study = root["study"].as_table();
  if (study == nullptr) throw UserError(SourceLocation{path, 1}, "study", "missing [study] table");
  CheckKeys(path, *study, "study.", {"kind", "model", "name", "description", "set"});
  const ModelStudy model_study =
      LoadModelStudy(RelativeTo(path, GetString(path, *study, "model", "study.", true)));
  const std::unique_ptr<Model> model = SpectralModelOf(path, *study, model_study);
  std::vector<Assignment> common;
  if (const toml::node* set = study->get("set"))
    common = InlineAssignments(path, *set, "study.set");

  // [fit]
  const auto* fit = root["fit"].as_table();
  if (fit == nullptr) throw UserError(SourceLocation{path, 0}, "fit", "missing [fit] table");
  CheckKeys(path, *fit, "fit.",
            {"band_hz", "cost", "loss", "loss_scale", "max_iterations", "derivatives",
             "relative_step", "bin_correlation", "channel_correlation", "confidence_level",
             "correlation_warning", "condition_warning"});
  const toml::node* band_node = fit->get("band_hz");
  if (band_node == nullptr)
    throw UserError(Where(path, *fit), "fit.band_hz", "missing key (e.g. [0.3, 10.0])");
  const auto* band = band_node->as_array();
  double band_lo = 0.0, band_hi = 0.0;
  {
    const bool ok =
        band != nullptr && band->size() == 2 && (*band)[0].is_number() && (*band)[1].is_number();
    if (ok) {
      band_lo = (*band)[0].value<double>().value_or(0.0);
      band_hi = (*band)[1].value<double>().value_or(0.0);
    }
    if (!ok || !(band_lo >= 0.0) || !(band_hi > band_lo) || !std::isfinite(band_hi)) {
      throw UserError(Where(path, *band_node), "fit.band_hz",
                      "expected [low, high] in Hz with 0 <= low < high");
    }
  }
  identify::IdentifyOptions fit_options;
  fit_options.cost = ParseCost(path, *fit);
  {
    fit_options.loss = GetChoice<identify::RobustLoss>(path, *fit, "loss", "fit.", "none",
                                                       {{"none", identify::RobustLoss::kNone},
                                                        {"huber", identify::RobustLoss::kHuber},
                                                        {"cauchy", identify::RobustLoss::kCauchy}});
    fit_options.derivatives =
        GetChoice<identify::Derivatives>(path, *fit, "derivatives", "fit.", "central",
                                         {{"central", identify::Derivatives::kCentral},
                                          {"ridders", identify::Derivatives::kRidders}});
    fit_options.bin_correlation = GetChoice<identify::BinCorrelation>(
        path, *fit, "bin_correlation", "fit.", "hann",
        {{"hann", identify::BinCorrelation::kHann}, {"none", identify::BinCorrelation::kNone}});
  }
  fit_options.loss_scale =
      GetNumber(path, *fit, "loss_scale", "fit.", false, fit_options.loss_scale);
  fit_options.max_iterations = static_cast<int>(
      GetInteger(path, *fit, "max_iterations", "fit.", false, fit_options.max_iterations));
  fit_options.relative_step =
      GetNumber(path, *fit, "relative_step", "fit.", false, fit_options.relative_step);
  fit_options.confidence_level =
      GetNumber(path, *fit, "confidence_level", "fit.", false, fit_options.confidence_level);
  fit_options.correlation_warning =
      GetNumber(path, *fit, "correlation_warning", "fit.", false, fit_options.correlation_warning);
  fit_options.condition_warning =
      GetNumber(path, *fit, "condition_warning", "fit.", false, fit_options.condition_warning);
  if (const toml::node* flag = fit->get("channel_correlation")) {
    const auto value = flag->value<bool>();
    if (!value)
      throw UserError(Where(path, *flag), "fit.channel_correlation", "expected true or false");
    fit_options.channel_correlation = *value;
  }
  fit_options.threads = options.threads > 0 ? options.threads : 1;
  {
    std::string error;
    if (!fit_options.IsValid(&error)) throw UserError(Where(path, *fit), "fit", error);
  }

  // [[data]]
  const auto* data = root["data"].as_array();
  if (data == nullptr || data->empty()) {
    throw UserError(SourceLocation{path, 0}, "data", "an identify study needs [[data]]");
  }
  const std::vector<SpectralOutput> known_outputs = model->spectral()->Outputs();
  std::vector<PlannedRun> planned;
  planned.reserve(data->size());
  std::set<std::string> run_names;
  for (size_t i = 0; i < data->size(); ++i) {
    const std::string context = "data[" + std::to_string(i) + "].";
    const auto* entry = (*data)[i].as_table();
    if (entry == nullptr) throw UserError(Where(path, (*data)[i]), context, "expected a table");
    CheckKeys(path, *entry, context, {"file", "name", "set", "channels", "averages"});
    const std::string file = RelativeTo(path, GetString(path, *entry, "file", context, true));
    std::string name = GetString(path, *entry, "name", context, false,
                                 std::filesystem::path(file).stem().string());
    if (!run_names.insert(name).second) {
      throw UserError(Where(path, *entry), context + "name",
                      "two runs named '" + name + "' (give each [[data]] a distinct name)");
    }
    std::vector<Assignment> assignments = common;
    if (const toml::node* set = entry->get("set")) {
      const auto own = InlineAssignments(path, *set, context + "set");
      assignments.insert(assignments.end(), own.begin(), own.end());
    }
    assignments.insert(assignments.end(), options.overrides.begin(), options.overrides.end());
    signal::MeasuredPsdReadOptions read;
    if (entry->get("averages") != nullptr) {
      read.averages = GetNumber(path, *entry, "averages", context, true);
      std::string error;
      if (!read.IsValid(&error))
        throw UserError(Where(path, *entry->get("averages")), context + "averages", error);
    }
    const toml::node* channels_node = entry->get("channels");
    if (channels_node == nullptr)
      throw UserError(Where(path, *entry), context + "channels", "missing key");
    const auto* channels = channels_node->as_table();
    if (channels == nullptr || channels->empty()) {
      throw UserError(Where(path, *channels_node), context + "channels",
                      "expected { data_column = \"model_output\", ... }");
    }
    if (!std::filesystem::exists(file)) {
      throw UserError(Where(path, *entry->get("file")), context + "file",
                      "file not found: " + file);
    }
    const signal::MeasuredPsd psd = signal::ReadMeasuredPsdCsv(file, read);

    ResolvedModel resolved = Resolve(model_study, assignments);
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
      if (f > 0.0 && f >= band_lo && f <= band_hi) {
        rows.push_back(k);
        plan.run.frequency_hz.push_back(f);
      }
    }
    if (rows.size() < 2) {
      throw UserError(Where(path, *band_node), "fit.band_hz",
                      "fewer than 2 frequencies of " + file + " lie in the band [" +
                          std::to_string(band_lo) + ", " + std::to_string(band_hi) + "] Hz");
    }
    for (const auto& [column_key, output_node] : *channels) {
      const std::string column(column_key.str());
      const SourceLocation where = Where(path, output_node);
      const auto output = output_node.value<std::string>();
      if (!output)
        throw UserError(where, context + "channels." + column,
                        "expected a model output name (string)");
      const SpectralOutput* spec = nullptr;
      for (const auto& o : known_outputs) {
        if (o.name == *output) {
          spec = &o;
          break;
        }
      }
      if (spec == nullptr) {
        std::string list;
        for (const auto& o : known_outputs) list += (list.empty() ? "" : ", ") + o.name;
        throw UserError(where, context + "channels." + column,
                        "the " + std::string(model->name()) + " model has no output PSD '" +
                            *output + "' (known: " + list + ")");
      }
      const signal::Channel* channel = psd.Find(column);
      if (channel == nullptr) {
        std::string list;
        for (const auto& c : psd.channels) list += (list.empty() ? "" : ", ") + c.column.name;
        throw UserError(where, context + "channels." + column,
                        "no column '" + column + "' in " + file + " (columns: " + list + ")");
      }
      // Unit: the data column's unit converted to the output's (squared for a PSD).
      std::string error;
      const auto output_unit = signal::ParseColumnUnit(spec->unit, &error);
      RAILOPT_CHECK(output_unit.has_value(), "model output units parse: " + error);
      if (!(channel->column.parsed.dimension == output_unit->dimension)) {
        throw UserError(where, context + "channels." + column,
                        "wrong units: column '" + channel->column.name + "' of " + file +
                            " is in " + channel->column.unit + ", the output '" + *output +
                            "' in " + spec->unit);
      }
      const double factor = channel->column.parsed.factor / output_unit->factor;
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
      plan.run.channels.push_back(std::move(fc));
    }
    planned.push_back(std::move(plan));
  }
  // The runs' ParameterSets point to their own resolved model's schema, which
  // `planned` keeps alive until the fit is over.
  std::vector<identify::FitRun> runs;
  for (const auto& p : planned) runs.push_back(p.run);

  // [[parameters]]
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
    CheckKeys(path, *entry, context, {"key", "lower", "upper", "initial", "scale"});
    identify::FitParameter p;
    p.key = GetString(path, *entry, "key", context, true);
    p.where = Where(path, *entry->get("key"));
    p.lower = GetNumber(path, *entry, "lower", context, true);
    p.upper = GetNumber(path, *entry, "upper", context, true);
    const ParameterSpec* spec = runs.front().base.schema().Find(p.key);
    if (spec == nullptr) {
      throw UserError(p.where, context + "key", "the model has no parameter '" + p.key + "'");
    }
    if (spec->kind != ParameterSpec::Kind::kReal) {
      throw UserError(p.where, context + "key",
                      "'" + p.key + "' is not a real parameter; only those can be fitted");
    }
    const double model_value = runs.front().base.Real(p.key);
    p.initial = GetNumber(path, *entry, "initial", context, false, model_value);
    const std::string scale =
        GetString(path, *entry, "scale", context, false, p.lower > 0.0 ? "log" : "linear");
    if (scale == "log") {
      p.log_scale = true;
      if (!(p.lower > 0.0)) {
        throw UserError(Where(path, *entry->get("lower")), context + "lower",
                        "a log-scaled parameter needs lower > 0");
      }
    } else if (scale == "linear") {
      p.log_scale = false;
    } else {
      throw UserError(Where(path, *entry->get("scale")), context + "scale",
                      "expected \"log\" or \"linear\", got \"" + scale + "\"");
    }
    if (!(p.lower < p.upper)) {
      throw UserError(Where(path, *entry->get("upper")), context + "upper",
                      "upper must be > lower");
    }
    for (const char* bound : {"lower", "upper"}) {
      const double value = std::string(bound) == "lower" ? p.lower : p.upper;
      const std::string problem = spec->Check(value);
      if (!problem.empty())
        throw UserError(Where(path, *entry->get(bound)), context + bound, problem);
    }
    if (!(p.initial >= p.lower && p.initial <= p.upper)) {
      const toml::node* node = entry->get("initial");
      throw UserError(node ? Where(path, *node) : p.where, context + "initial",
                      "initial value " + std::to_string(p.initial) + " outside [lower, upper] = [" +
                          std::to_string(p.lower) + ", " + std::to_string(p.upper) + "]");
    }
    parameters.push_back(std::move(p));
  }

  const identify::IdentifySummary summary =
      identify::Identify(*model->spectral(), runs, parameters, fit_options);
  if (options.show_progress) std::fprintf(stderr, "%s\n", summary.FullReport().c_str());

  StudyResult result;
  result.path = path;
  result.kind = "identify";
  result.name =
      GetString(path, *study, "name", "study.", false, std::filesystem::path(path).stem().string());
  result.title = GetString(path, *study, "description", "study.", false);
  CaseResult c;
  c.name = "fit";
  c.model_name = std::string(model->name());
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
  result.cases.push_back(std::move(c));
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
  result.summary = {{"cost", identify::ToString(fit_options.cost)},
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
  result.goal_met = summary.converged;
  return result;
}

}  // namespace railopt::runner
