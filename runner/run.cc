#include "runner/run.h"

#include <omp.h>
#include <toml++/toml.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "runner/design_study.h"
#ifdef HAVE_RAILOPT_IDENTIFY
#include "runner/identify_study.h"
#endif
#include "runner/pareto_study.h"
#include "runner/toml_util.h"

namespace railopt::runner {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

CaseResult EvaluateCase(const std::string& name, const ResolvedModel& resolved,
                        const RunOptions& options) {
  CaseResult result;
  result.name = name;
  result.model_name = std::string(resolved.model->name());
  for (const auto& spec : resolved.model->schema().specs()) {
    result.inputs.emplace_back(spec.key, resolved.parameters.Value(spec.key));
  }
  EvaluationOptions evaluation_options;
  evaluation_options.record_tables = options.record_tables;
  const auto start = std::chrono::steady_clock::now();
  result.evaluation = resolved.model->Evaluate(resolved.parameters, evaluation_options);
  result.wall_time_s = Seconds(start);
  std::string bad;
  if (result.evaluation.ok() && !result.evaluation.metrics.AllFinite(&bad)) {
    result.evaluation =
        Evaluation::Failure(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");
  }
  return result;
}

namespace {

struct PlannedCase {
  std::string name;
  ResolvedModel resolved;
};

StudyResult RunReproduce(const std::string& path, const RunOptions& options) {
  const toml::table root = ParseTomlFile(path);
  CheckKeys(path, root, "", {"study", "cases"});
  const toml::table& study = *root["study"].as_table();
  CheckKeys(path, study, "study.", {"kind", "title", "output", "name", "description"});
  StudyResult result;
  result.path = path;
  result.kind = "reproduce";
  result.title = GetString(path, study, "title", "study.", false);
  result.name = GetString(path, study, "name", "study.", false);
  if (result.name.empty()) result.name = std::filesystem::path(path).stem().string();
  result.report_file = GetString(path, study, "output", "study.", false);
  if (result.report_file.empty()) result.report_file = result.name + ".md";

  const auto* cases = root["cases"].as_array();
  if (cases == nullptr || cases->empty()) {
    throw UserError(SourceLocation{path, 0}, "cases", "a reproduce study needs [[cases]]");
  }
  // Resolve every case first: all bad input is reported before any evaluation.
  std::vector<PlannedCase> planned;
  std::set<std::string> names;
  for (size_t i = 0; i < cases->size(); ++i) {
    const auto* entry = (*cases)[i].as_table();
    const std::string context = "cases[" + std::to_string(i) + "].";
    if (entry == nullptr) throw UserError(Where(path, (*cases)[i]), context, "expected a table");
    CheckKeys(path, *entry, context, {"name", "model", "set", "expect"});
    const std::string name = GetString(path, *entry, "name", context, true);
    if (!names.insert(name).second) {
      throw UserError(Where(path, *entry), context + "name", "duplicate case name '" + name + "'");
    }
    const std::string model_path =
        RelativeTo(path, GetString(path, *entry, "model", context, true));
    const ModelStudy model_study = LoadModelStudy(model_path);
    std::vector<Assignment> assignments;
    if (const toml::node* set = entry->get("set")) {
      assignments = InlineAssignments(path, *set, context + "set");
    }
    for (const auto& o : options.overrides) assignments.push_back(o);
    PlannedCase plan{name, Resolve(model_study, assignments)};
    const auto metric_names = plan.resolved.model->metric_names();
    if (const toml::node* expect = entry->get("expect")) {
      const auto* list = expect->as_array();
      if (list == nullptr)
        throw UserError(Where(path, *expect), context + "expect", "expected an array");
      for (size_t j = 0; j < list->size(); ++j) {
        const std::string row_context = context + "expect[" + std::to_string(j) + "].";
        const auto* row = (*list)[j].as_table();
        if (row == nullptr)
          throw UserError(Where(path, (*list)[j]), row_context, "expected a table");
        CheckKeys(path, *row, row_context,
                  {"metric", "thesis", "tolerance_pct", "source", "reason", "reproduced"});
        Expectation e;
        e.case_name = name;
        e.metric = GetString(path, *row, "metric", row_context, true);
        bool known = false;
        for (const auto& m : metric_names) known = known || m == e.metric;
        if (!known) {
          throw UserError(Where(path, *row), row_context + "metric",
                          "model '" + std::string(plan.resolved.model->name()) +
                              "' has no metric '" + e.metric + "'");
        }
        e.thesis = GetNumber(path, *row, "thesis", row_context, true);
        e.tolerance_pct = GetNumber(path, *row, "tolerance_pct", row_context, true);
        e.source = GetString(path, *row, "source", row_context, true);
        e.reason = GetString(path, *row, "reason", row_context, true);
        if (const toml::node* reproduced = row->get("reproduced")) {
          const auto flag = reproduced->value<bool>();
          if (!flag)
            throw UserError(Where(path, *reproduced), row_context + "reproduced",
                            "expected true or false");
          e.asserted = *flag;
        }
        result.expectations.push_back(std::move(e));
      }
    }
    planned.push_back(std::move(plan));
  }

  result.cases.resize(planned.size());
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  // Each case owns its model instance, so cases run in parallel whatever the
  // model's thread safety, except models that refuse all concurrency.
  bool all_threadable = true;
  for (const auto& plan : planned) {
    all_threadable = all_threadable && plan.resolved.model->thread_safety() != ThreadSafety::kNone;
  }
  const int n = static_cast<int>(planned.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(all_threadable ? threads : 1)
  for (int i = 0; i < n; ++i) {
    const auto& plan = planned[static_cast<size_t>(i)];
    result.cases[static_cast<size_t>(i)] = EvaluateCase(plan.name, plan.resolved, options);
  }
  for (auto& e : result.expectations) {
    e.computed = std::numeric_limits<double>::quiet_NaN();
    for (const auto& c : result.cases) {
      if (c.name != e.case_name || !c.evaluation.ok()) continue;
      if (const double* value = c.evaluation.metrics.Find(e.metric)) e.computed = *value;
    }
  }
  return result;
}

}  // namespace

double Expectation::difference_pct() const {
  if (thesis == 0.0) return computed == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return 100.0 * (computed - thesis) / std::fabs(thesis);
}

bool Expectation::within() const {
  return std::isfinite(computed) && std::fabs(difference_pct()) <= tolerance_pct;
}

bool StudyResult::success() const {
  if (!goal_met) return false;
  // Failed points of a sweep, or of an optimizer's exploration, are results.
  if (kind == "sweep" || kind == "optimize" || kind == "pareto") return true;
  for (const auto& c : cases) {
    if (!c.evaluation.ok()) return false;
  }
  for (const auto& e : expectations) {
    if (e.asserted && !e.within()) return false;
  }
  return true;
}

bool StudyResult::record_complete() const { return !summary.contains("recorder_error"); }

ExitCode StudyExitCode(const StudyResult& result, bool interrupted) {
  if (interrupted) return kExitInterrupted;
  if (!result.record_complete()) return kExitRecordIncomplete;
  return result.success() ? kExitSuccess : kExitFailedCase;
}

StudyResult RunStudy(const std::string& path, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::string kind = StudyKind(path);
  StudyResult result;
  if (kind == "evaluate") {
    const ModelStudy study = LoadModelStudy(path);
    const ResolvedModel resolved = Resolve(study, options.overrides);
    result.path = path;
    result.kind = kind;
    result.name = study.name;
    result.title = study.description;
    result.cases.push_back(EvaluateCase(study.name, resolved, options));
  } else if (kind == "reproduce") {
    result = RunReproduce(path, options);
  } else if (kind == "optimize") {
    result = RunOptimize(path, options);
  } else if (kind == "sweep") {
    result = RunSweep(path, options);
#ifdef HAVE_RAILOPT_IDENTIFY
  } else if (kind == "identify") {
    result = RunIdentify(path, options);
#endif
  } else if (kind == "pareto") {
    result = RunPareto(path, options);
  } else {
    throw UserError(SourceLocation{path, 0}, "study.kind",
                    "unknown study kind '" + kind +
                        "' (known: evaluate, reproduce, optimize, sweep, pareto, identify)");
  }
  result.wall_time_s = Seconds(start);
  return result;
}

}  // namespace railopt::runner
