#include <algorithm>
#include <cmath>
#include <limits>

#include <railopt/core/format.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/base/json_values.h>
#include <railopt/runner/design/step_check.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

constexpr size_t kMostVariablesForAllCorners = 6;

std::vector<std::string> DefaultMetrics(const DesignStudy& design) {
  std::vector<std::string> metrics = design.objectives;
  for (const auto& term : design.terms) metrics.push_back(term.metric);
  for (const auto& constraint : design.constraints) metrics.push_back(constraint.metric);
  std::vector<std::string> unique;
  for (const auto& m : metrics) {
    if (std::find(unique.begin(), unique.end(), m) == unique.end()) unique.push_back(m);
  }
  return unique;
}

std::vector<std::string> MetricList(const std::string& path, const toml::table& table,
                                    const ResolvedModel& resolved, const DesignStudy& design) {
  const Model& model = *resolved.model;
  const toml::node* node = table.get("metrics");
  if (node == nullptr) return DefaultMetrics(design);
  const auto* list = node->as_array();
  if (list == nullptr || list->empty()) {
    throw UserError(Where(path, *node), "step_check.metrics", "expected metric names");
  }
  const auto known = model.metric_names();
  std::vector<std::string> metrics;
  for (const auto& entry : *list) {
    const auto name = entry.value<std::string>();
    if (!name || std::find(known.begin(), known.end(), *name) == known.end()) {
      throw UserError(
          Where(path, entry), "step_check.metrics",
          "model '" + std::string(model.name()) + "' has no metric '" + name.value_or("?") + "'");
    }
    RequireComputedMetric(model, resolved.parameters, *name, "[step_check] metric",
                          Where(path, entry), "step_check.metrics");
    metrics.push_back(*name);
  }
  return metrics;
}

double RelativeErrorPct(double at_step, double at_half_step) {
  if (at_half_step == 0.0) return at_step == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return 100.0 * std::fabs(at_step - at_half_step) / std::fabs(at_half_step);
}

}  // namespace

std::optional<StepCheckSpec> ParseStepCheck(const std::string& path, const toml::table& root,
                                            const DesignStudy& design) {
  const toml::node* node = root.get("step_check");
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) throw UserError(Where(path, *node), "step_check", "expected a table");
  CheckKeys(path, *table, "step_check.", {"key", "max_error_pct", "metrics"});
  const ResolvedModel resolved = Resolve(design.model_study, design.set);
  StepCheckSpec spec;
  spec.key = GetString(path, *table, "key", "step_check.", true);
  const ParameterSpec* step = resolved.model->schema().Find(spec.key);
  if (step == nullptr || step->kind != ParameterSpec::Kind::kReal ||
      !(resolved.parameters.Real(spec.key) > 0.0)) {
    throw UserError(Where(path, *table->get("key")), "step_check.key",
                    "model '" + std::string(resolved.model->name()) +
                        "' has no positive real key '" + spec.key + "'");
  }
  spec.max_error_pct = GetNumber(path, *table, "max_error_pct", "step_check.", true);
  if (!(spec.max_error_pct > 0.0)) {
    throw UserError(Where(path, *table->get("max_error_pct")), "step_check.max_error_pct",
                    "expected a bound > 0 (percent)");
  }
  spec.metrics = MetricList(path, *table, resolved, design);
  return spec;
}

std::vector<std::vector<double>> StepCheckDesigns(size_t n) {
  std::vector<std::vector<double>> points;
  if (n <= kMostVariablesForAllCorners) {
    for (size_t mask = 0; mask < (size_t{1} << n); ++mask) {
      std::vector<double> corner(n);
      for (size_t i = 0; i < n; ++i) corner[i] = (mask >> i) & 1U ? 1.0 : 0.0;
      points.push_back(std::move(corner));
    }
  } else {
    for (size_t i = 0; i < n; ++i) {
      for (double end : {0.0, 1.0}) {
        std::vector<double> point(n, 0.5);
        point[i] = end;
        points.push_back(std::move(point));
      }
    }
  }
  points.push_back(std::vector<double>(n, 0.5));
  return points;
}

StepCheckResult RunStepCheck(const StepCheckSpec& spec, const DesignStudy& design,
                             const ResolvedModel& resolved, int threads) {
  StepCheckResult result;
  result.key = spec.key;
  result.step = resolved.parameters.Real(spec.key);
  result.max_error_pct = spec.max_error_pct;
  ParameterSet half = resolved.parameters;
  half.Set(spec.key, result.step / 2.0, resolved.parameters.Source(spec.key));
  const auto coarse =
      optim::ModelProblem::MetricsOnly(resolved.model->Clone(), resolved.parameters, design.space);
  const auto fine = optim::ModelProblem::MetricsOnly(resolved.model->Clone(), half, design.space);
  const auto points = StepCheckDesigns(design.space.size());
  const auto at_step = optim::BatchEvaluator(*coarse, threads).Evaluate(points);
  const auto at_half = optim::BatchEvaluator(*fine, threads).Evaluate(points);
  result.designs = points.size();
  for (size_t d = 0; d < points.size(); ++d) {
    if (!at_step[d].ok() || !at_half[d].ok()) {
      ++result.failed_designs;
      continue;
    }
    const auto values = design.space.FromUnit(points[d]);
    std::vector<std::pair<std::string, double>> inputs;
    for (size_t i = 0; i < values.size(); ++i) {
      inputs.emplace_back(design.space.variables()[i].key, values[i]);
    }
    for (const auto& metric : spec.metrics) {
      const double a = at_step[d].metrics.Get(metric), b = at_half[d].metrics.Get(metric);
      result.rows.push_back({inputs, metric, a, b, RelativeErrorPct(a, b)});
    }
  }
  return result;
}

const StepCheckRow* StepCheckResult::worst() const {
  const StepCheckRow* worst_row = nullptr;
  for (const auto& row : rows) {
    if (worst_row == nullptr || !(row.error_pct <= worst_row->error_pct)) worst_row = &row;
  }
  return worst_row;
}

bool StepCheckResult::passed() const {
  const StepCheckRow* w = worst();
  return w == nullptr || w->error_pct <= max_error_pct;
}

void RequirePassed(const std::string& path, const StepCheckResult& result) {
  if (result.passed()) return;
  const StepCheckRow& w = *result.worst();
  std::string design;
  for (const auto& [key, value] : w.inputs) {
    design += (design.empty() ? "" : ", ") + key + " = " + FormatNumber(value, 4);
  }
  throw UserError(SourceLocation{path, 0}, "step_check",
                  w.metric + " changes by " + FormatNumber(w.error_pct, 3) + " % between " +
                      result.key + " = " + FormatNumber(result.step, 4) + " and half of it at " +
                      design + ", above max_error_pct = " + FormatNumber(result.max_error_pct, 3) +
                      ": the step is too coarse for this box (a smaller step, or the "
                      "error-controlled integrator)");
}

nlohmann::json ToJson(const StepCheckResult& result) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : result.rows) {
    nlohmann::json inputs = nlohmann::json::object();
    for (const auto& [key, value] : row.inputs) inputs[key] = value;
    rows.push_back({{"inputs", inputs},
                    {"metric", row.metric},
                    {"at_step", NumberJson(row.at_step)},
                    {"at_half_step", NumberJson(row.at_half_step)},
                    {"error_pct", NumberJson(row.error_pct)}});
  }
  const StepCheckRow* w = result.worst();
  return {{"key", result.key},
          {"step", result.step},
          {"max_error_pct", result.max_error_pct},
          {"designs", result.designs},
          {"failed_designs", result.failed_designs},
          {"worst_error_pct", NumberJson(w != nullptr ? w->error_pct : 0.0)},
          {"passed", result.passed()},
          {"rows", rows}};
}

nlohmann::json CheckStudyStep(const std::optional<StepCheckSpec>& spec, const DesignStudy& design,
                              const ResolvedModel& resolved, int threads) {
  if (!spec) return nullptr;
  const StepCheckResult result = RunStepCheck(*spec, design, resolved, threads);
  RequirePassed(design.path, result);
  return ToJson(result);
}

}  // namespace railopt::runner
