#include <railopt/runner/kinds/sensitivity/sensitivity_study.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

// The most evaluations a study may ask for (its points are built when it is
// parsed): far beyond what the engine runs, short of exhausting the memory.
constexpr size_t kMaxSensitivityPoints = 10'000'000;
// Morris levels of an input without finite bounds (normal, lognormal) span
// its central 99 % (Saltelli et al. 2008, 3.3): its quantiles at 0 and 1 are
// infinite.
constexpr double kMorrisTail = 0.005;

// The field of a distribution parameter by its name (DistributionParameterNames).
double& ParameterField(optim::DistributionParameters& p, const std::string& name) {
  if (name == "lower") return p.lower;
  if (name == "upper") return p.upper;
  if (name == "mode") return p.mode;
  if (name == "mean") return p.mean;
  RAILOPT_CHECK(name == "std", "an unknown distribution parameter " + name);
  return p.std;
}

SensitivityInput ParseInput(const std::string& path, const toml::node& node, size_t index,
                            std::unique_ptr<optim::Distribution>* marginal) {
  const std::string context = "inputs[" + std::to_string(index) + "].";
  const auto* table = node.as_table();
  if (table == nullptr) throw UserError(Where(path, node), context, "expected a table");
  CheckKeys(path, *table, context,
            {"key", "distribution", "lower", "upper", "mode", "mean", "std"});
  SensitivityInput input;
  input.key = GetString(path, *table, "key", context, true);
  input.where = Where(path, *table);
  input.distribution = GetString(path, *table, "distribution", context, true);
  const auto names = optim::DistributionParameterNames(input.distribution);
  if (names.empty()) {
    std::string known;
    for (const auto& n : optim::DistributionNames()) known += (known.empty() ? "" : ", ") + n;
    throw UserError(Where(path, *table->get("distribution")), context + "distribution",
                    "unknown distribution '" + input.distribution + "' (known: " + known + ")");
  }
  for (const char* field : {"lower", "upper", "mode", "mean", "std"}) {
    const bool takes = std::find(names.begin(), names.end(), field) != names.end();
    if (!takes && table->contains(field)) {
      throw UserError(Where(path, *table->get(field)), context + field,
                      "a " + input.distribution + " input takes no " + field);
    }
    if (takes) {
      ParameterField(input.parameters, field) = GetNumber(path, *table, field, context, true);
    }
  }
  try {
    *marginal = optim::MakeDistribution(input.distribution, input.parameters);
  } catch (const std::invalid_argument& error) {
    throw UserError(input.where, context + "distribution", input.key + ": " + error.what());
  }
  return input;
}

std::vector<optim::Correlation> ParseCorrelations(const std::string& path, const toml::table& root,
                                                  const std::vector<SensitivityInput>& inputs) {
  std::vector<optim::Correlation> correlations;
  for (const auto& [table, context] : ArrayOfTables(path, root, "correlations")) {
    CheckKeys(path, *table, context, {"keys", "rho"});
    const auto* keys = (*table)["keys"].as_array();
    if (keys == nullptr || keys->size() != 2 || !(*keys)[0].is_string() ||
        !(*keys)[1].is_string()) {
      throw UserError(Where(path, *table), context + "keys", "expected two input keys");
    }
    optim::Correlation c;
    size_t* ends[] = {&c.a, &c.b};
    for (size_t e = 0; e < 2; ++e) {
      const std::string key = (*keys)[e].as_string()->get();
      const auto it = std::find_if(inputs.begin(), inputs.end(),
                                   [&](const SensitivityInput& in) { return in.key == key; });
      if (it == inputs.end()) {
        throw UserError(Where(path, (*keys)[e]), context + "keys",
                        "'" + key + "' is no [[inputs]] key");
      }
      *ends[e] = static_cast<size_t>(it - inputs.begin());
    }
    c.rho = GetNumber(path, *table, "rho", context, true);
    correlations.push_back(c);
  }
  return correlations;
}

void ParseMethod(const std::string& path, const toml::table& root, const ResolvedModel& resolved,
                 SensitivitySpec* spec) {
  const Model& model = *resolved.model;
  const auto* s = root["sensitivity"].as_table();
  if (s == nullptr)
    throw UserError(SourceLocation{path, 0}, "sensitivity", "missing [sensitivity]");
  const std::string c = "sensitivity.";
  CheckKeys(path, *s, c,
            {"method", "samples", "seed", "metrics", "bootstrap", "confidence", "levels"});
  spec->method = GetChoice<SensitivitySpec::Method>(
      path, *s, "method", c, "sobol",
      {{"sobol", SensitivitySpec::Method::kSobol}, {"morris", SensitivitySpec::Method::kMorris}});
  const bool sobol = spec->method == SensitivitySpec::Method::kSobol;
  const std::int64_t samples = GetInteger(path, *s, "samples", c, true);
  const std::int64_t levels = GetInteger(path, *s, "levels", c, false, 4);
  const std::int64_t bootstrap = GetInteger(path, *s, "bootstrap", c, false, 1000);
  spec->seed = static_cast<std::uint64_t>(GetInteger(path, *s, "seed", c, false, 1));
  spec->bootstrap.confidence = GetNumber(path, *s, "confidence", c, false, 0.95);
  const size_t k = spec->inputs.size();
  const double per_sample =
      sobol ? static_cast<double>(spec->joint->groups().size() + 2) : static_cast<double>(k + 1);
  if (samples < 2 || static_cast<double>(samples) * per_sample > kMaxSensitivityPoints) {
    throw UserError(Where(path, *s->get("samples")), c + "samples",
                    "samples must be >= 2 and give at most " +
                        std::to_string(kMaxSensitivityPoints) + " evaluations");
  }
  if (levels < 2 || levels % 2 != 0 || levels > 1000) {
    throw UserError(Where(path, *s), c + "levels", "Morris levels must be even, in [2, 1000]");
  }
  if (bootstrap < 10 || bootstrap > 100000) {
    throw UserError(Where(path, *s), c + "bootstrap",
                    "bootstrap resamples must be in [10, 100000]");
  }
  if (!(spec->bootstrap.confidence > 0.0 && spec->bootstrap.confidence < 1.0)) {
    throw UserError(Where(path, *s), c + "confidence", "confidence must lie in (0, 1)");
  }
  if (!sobol && spec->joint->correlated()) {
    throw UserError(Where(path, *root.get("correlations")), "correlations",
                    "Morris screening moves one input at a time: correlated inputs need "
                    "method = \"sobol\" (their group's indices)");
  }
  spec->samples = static_cast<size_t>(samples);
  spec->levels = static_cast<size_t>(levels);
  spec->bootstrap.resamples = static_cast<size_t>(bootstrap);
  const auto known = model.metric_names();
  spec->metrics = known;
  if (const toml::node* metrics = s->get("metrics")) {
    const auto* list = metrics->as_array();
    if (list == nullptr || list->empty())
      throw UserError(Where(path, *metrics), c + "metrics", "expected metric names");
    spec->metrics.clear();
    for (const auto& entry : *list) {
      const auto* name = entry.as_string();
      if (name == nullptr || std::find(known.begin(), known.end(), name->get()) == known.end()) {
        throw UserError(Where(path, entry), c + "metrics",
                        "model '" + std::string(model.name()) + "' has no metric " +
                            (name ? "'" + name->get() + "'" : std::string("of that type")));
      }
      RequireComputedMetric(model, resolved.parameters, name->get(), "sensitivity output",
                            Where(path, entry), c + "metrics");
      spec->metrics.push_back(name->get());
    }
  }
}

// The output's values at every point (NaN where the evaluation failed).
std::vector<double> MetricValues(const std::vector<optim::FitnessResult>& results, size_t count,
                                 const std::string& metric) {
  std::vector<double> values(count, std::numeric_limits<double>::quiet_NaN());
  for (size_t p = 0; p < count; ++p) {
    if (!results[p].ok()) continue;
    if (const double* v = results[p].metrics.Find(metric)) values[p] = *v;
  }
  return values;
}

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}
nlohmann::json IntervalJson(const optim::Interval& i) {
  if (!std::isfinite(i.lower) || !std::isfinite(i.upper)) return nullptr;
  return nlohmann::json::array({i.lower, i.upper});
}

// Whether Morris samples the distribution's ends: a bounded one's bounds, an
// unbounded one's (normal, lognormal) central 1 - 2 kMorrisTail.
bool Bounded(const optim::Distribution& m) {
  return std::isfinite(m.lower()) && std::isfinite(m.upper());
}

// Refuses an input whose distribution puts values outside its key's valid
// range: a bounded distribution's bounds, an unbounded one's quantiles at
// 1e-9 and 1 - 1e-9, must be valid values. A rarer value is a failed
// evaluation like any other.
void CheckSupports(const SensitivitySpec& spec, const ParameterSchema& schema) {
  for (size_t i = 0; i < spec.inputs.size(); ++i) {
    const optim::Distribution& m = spec.joint->marginal(i);
    const ParameterSpec* key = schema.Find(spec.inputs[i].key);
    for (double p : {1e-9, 1.0 - 1e-9}) {
      const double value = m.Quantile(Bounded(m) ? std::round(p) : p);
      const std::string problem = key->Check(value);
      if (!problem.empty()) {
        char text[32];
        std::snprintf(text, sizeof text, "%.6g", value);
        throw UserError(spec.inputs[i].where, spec.inputs[i].key,
                        "the " + spec.inputs[i].distribution + " distribution reaches " + text +
                            ": " + problem);
      }
    }
  }
}

}  // namespace

void ParseSensitivity(const StudySource& source, const toml::table& root, const RunOptions& options,
                      SensitivitySpec* spec) {
  const std::string& path = source.path;
  CheckKeys(path, root, "", {"study", "inputs", "correlations", "sensitivity"});
  spec->study = LoadStudyModel(source, root, options.overrides);
  const auto* list = root["inputs"].as_array();
  if (list == nullptr || list->empty())
    throw UserError(SourceLocation{path, 0}, "inputs", "the study needs [[inputs]]");
  std::vector<std::unique_ptr<optim::Distribution>> marginals;
  std::vector<optim::Variable> variables;
  for (size_t i = 0; i < list->size(); ++i) {
    marginals.emplace_back();
    spec->inputs.push_back(ParseInput(path, (*list)[i], i, &marginals.back()));
    const auto& m = *marginals.back();
    variables.push_back({spec->inputs.back().key, m.lower(), m.upper(),
                         optim::Variable::Scale::kValue, spec->inputs.back().where});
  }
  const auto correlations = ParseCorrelations(path, root, spec->inputs);
  try {
    spec->joint = std::make_shared<optim::JointDistribution>(std::move(marginals), correlations);
  } catch (const std::invalid_argument& error) {
    throw UserError(Where(path, *root.get("correlations")), "correlations", error.what());
  }
  spec->study.space = optim::DesignSpace(std::move(variables));
  const ResolvedModel resolved = Resolve(spec->study.model_study, spec->study.set);
  spec->study.space.Validate(resolved.model->schema());  // known real keys, once each
  CheckSupports(*spec, resolved.model->schema());
  ParseMethod(path, root, resolved, spec);
}

SensitivityPoints MakeSensitivityPoints(const SensitivitySpec& spec) {
  SensitivityPoints points;
  const optim::JointDistribution& joint = *spec.joint;
  const size_t k = joint.size();
  if (spec.method == SensitivitySpec::Method::kSobol) {
    points.sobol = optim::MakeSaltelliPlan(spec.samples, joint.groups(), k, spec.seed);
    for (const auto& u : points.sobol.points) points.values.push_back(joint.Values(u));
  } else {
    points.morris = optim::MakeMorrisPlan(spec.samples, spec.levels, k, spec.seed);
    for (const auto& x : points.morris.points) {
      std::vector<double> values(k);
      for (size_t i = 0; i < k; ++i) {
        const optim::Distribution& m = joint.marginal(i);
        const double p = Bounded(m) ? x[i] : kMorrisTail + (1.0 - 2.0 * kMorrisTail) * x[i];
        // A bounded input's grid ends are its bounds (Quantile(0) and (1)).
        values[i] = m.Quantile(p);
      }
      points.values.push_back(std::move(values));
    }
  }
  points.values.push_back(joint.Values(std::vector<double>(k, 0.5)));  // the medians
  return points;
}

nlohmann::json SensitivityInputsJson(const SensitivitySpec& spec) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& in : spec.inputs) {
    nlohmann::json entry = {{"key", in.key}, {"distribution", in.distribution}};
    auto p = in.parameters;
    for (const auto& name : optim::DistributionParameterNames(in.distribution))
      entry[name] = ParameterField(p, name);
    inputs.push_back(entry);
  }
  return inputs;
}

nlohmann::json SensitivityEstimates(const SensitivitySpec& spec, const SensitivityPoints& points,
                                    const std::vector<optim::FitnessResult>& results, int threads) {
  const bool sobol = spec.method == SensitivitySpec::Method::kSobol;
  const size_t count = points.values.size() - 1;  // the plan's, without the nominal design
  const auto& groups = spec.joint->groups();
  std::vector<nlohmann::json> per_metric(spec.metrics.size());
  std::vector<optim::SampleStatistics> statistics(spec.metrics.size());
  std::vector<size_t> rows(spec.metrics.size(), 0);
  const int team =
      std::max(1, std::min(optim::ResolveThreads(threads), static_cast<int>(spec.metrics.size())));
#pragma omp parallel for schedule(dynamic, 1) num_threads(team)
  for (size_t m = 0; m < spec.metrics.size(); ++m) {
    const auto values = MetricValues(results, count, spec.metrics[m]);
    optim::BootstrapOptions bootstrap = spec.bootstrap;
    bootstrap.seed = spec.seed ^ (0x9E3779B97F4A7C15ULL * (m + 1));  // a stream per metric
    nlohmann::json by_key = nlohmann::json::object();
    if (sobol) {
      const auto e = optim::EstimateSobol(points.sobol, values, bootstrap);
      rows[m] = e.rows_used;
      for (size_t g = 0; g < groups.size(); ++g) {
        for (size_t i : groups[g]) {
          nlohmann::json index = {
              {"first", nullptr}, {"first_ci", nullptr}, {"total", nullptr}, {"total_ci", nullptr}};
          if (e.defined) {
            index = {{"first", e.factors[g].first},
                     {"first_ci", IntervalJson(e.factors[g].first_ci)},
                     {"total", e.factors[g].total},
                     {"total_ci", IntervalJson(e.factors[g].total_ci)}};
          }
          if (groups[g].size() > 1) {
            index["group"] = nlohmann::json::array();
            for (size_t j : groups[g]) index["group"].push_back(spec.inputs[j].key);
          }
          by_key[spec.inputs[i].key] = index;
        }
      }
      // A and B: 2N independent draws of the inputs' joint distribution.
      statistics[m] = optim::Statistics(std::vector<double>(
          values.begin(), values.begin() + static_cast<long>(2 * spec.samples)));
    } else {
      const auto effects = optim::EstimateMorris(points.morris, values, bootstrap);
      for (size_t i = 0; i < effects.size(); ++i) {
        by_key[spec.inputs[i].key] = {{"mu", NumberOrNull(effects[i].mu)},
                                      {"mu_star", NumberOrNull(effects[i].mu_star)},
                                      {"mu_star_ci", IntervalJson(effects[i].mu_star_ci)},
                                      {"sigma", NumberOrNull(effects[i].sigma)},
                                      {"effects", effects[i].effects}};
      }
    }
    per_metric[m] = std::move(by_key);
  }
  nlohmann::json estimates = nlohmann::json::object();
  nlohmann::json& table = estimates[sobol ? "indices" : "elementary_effects"];
  table = nlohmann::json::object();
  for (size_t m = 0; m < spec.metrics.size(); ++m) table[spec.metrics[m]] = per_metric[m];
  if (!sobol) return estimates;
  estimates["samples_used"] = rows.empty() ? 0 : *std::min_element(rows.begin(), rows.end());
  for (const char* key : {"mean", "std", "quantiles"}) estimates[key] = nlohmann::json::object();
  for (size_t m = 0; m < spec.metrics.size(); ++m) {
    const auto& s = statistics[m];
    const std::string& name = spec.metrics[m];
    estimates["mean"][name] = NumberOrNull(s.mean);
    estimates["std"][name] = NumberOrNull(s.std);
    estimates["quantiles"][name] = {
        {"5", NumberOrNull(s.q05)}, {"50", NumberOrNull(s.q50)}, {"95", NumberOrNull(s.q95)}};
  }
  return estimates;
}

}  // namespace railopt::runner
