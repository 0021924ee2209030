#include "runner/design_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "optim/batch_evaluator.h"
#include "optim/optimizer.h"
#include "runner/toml_util.h"
#include "runner/version.h"

namespace railopt::runner {
namespace {

const toml::table& StudyTable(const std::string& path, const toml::table& root) {
  const auto* study = root["study"].as_table();
  if (study == nullptr) throw UserError(SourceLocation{path, 1}, "study", "missing [study] table");
  return *study;
}

optim::Variable ParseVariable(const std::string& path, const toml::node& node, size_t index,
                              std::vector<size_t>* levels) {
  const std::string context = "variables[" + std::to_string(index) + "].";
  const auto* table = node.as_table();
  if (table == nullptr) throw UserError(Where(path, node), context, "expected a table");
  CheckKeys(path, *table, context, {"key", "lower", "upper", "scale", "levels"});
  optim::Variable v;
  v.key = GetString(path, *table, "key", context, true);
  v.lower = GetNumber(path, *table, "lower", context, true);
  v.upper = GetNumber(path, *table, "upper", context, true);
  v.where = Where(path, *table->get("key"));
  v.scale = GetChoice<optim::Variable::Scale>(
      path, *table, "scale", context, "linear",
      {{"linear", optim::Variable::Scale::kLinear}, {"log", optim::Variable::Scale::kLog}});
  const std::int64_t level_count = GetInteger(path, *table, "levels", context, false, 5);
  if (level_count < 2) {
    throw UserError(Where(path, *table->get("levels")), context + "levels", "levels must be >= 2");
  }
  if (levels) levels->push_back(static_cast<size_t>(level_count));
  return v;
}

ResolvedModel ResolveDesign(const DesignStudy& design) {
  return Resolve(design.model_study, design.set);
}

std::string ReadText(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

StudyRecording OpenRecording(const std::string& path, const std::string& kind,
                             const RunOptions& options, std::uint64_t seed, long expected_total,
                             double study_wall_time_s) {
  StudyRecording recording;
  recording.monitor = std::make_unique<StudyMonitor>();
  StudyMonitor& monitor = *recording.monitor;
  monitor.expected_total = expected_total;
  monitor.max_wall_time_s =
      options.max_wall_time_s > 0.0 ? options.max_wall_time_s : study_wall_time_s;
  monitor.show_progress = options.show_progress;
  if (options.out_dir.empty()) return recording;
  const std::string text = ReadText(path);
  if (options.resume) {
    recording.recorder = CaseRecorder::OpenForResume(options.out_dir);
    const auto& meta = recording.recorder->metadata();
    if (meta.study_hash != ContentHash(text)) {
      throw UserError(SourceLocation{path, 0}, "",
                      "the study file changed since the run in " + options.out_dir +
                          " started; resume needs the same file (recorded hash " + meta.study_hash +
                          ")");
    }
    for (auto& c : recording.recorder->LoadCases()) {
      monitor.replay.emplace(PointKey(c.point), std::move(c));
    }
    std::fprintf(stderr, "[railopt] resuming: %zu evaluations recorded in %s\n",
                 monitor.replay.size(), options.out_dir.c_str());
  } else {
    RecorderMetadata meta;
    meta.study_path = std::filesystem::absolute(path).lexically_normal().string();
    meta.study_text = text;
    meta.study_hash = ContentHash(text);
    meta.code_version = kRailoptVersion;
    meta.kind = kind;
    for (const auto& o : options.override_texts) meta.overrides += o + "\n";
    meta.seed = seed;
    meta.threads = options.threads;
    recording.recorder = CaseRecorder::Create(options.out_dir, meta, options.overwrite);
  }
  recording.recorder->SetState("status", "running");
  monitor.recorder = recording.recorder.get();
  return recording;
}

void StudyRecording::Finish(StudyResult* result) {
  if (!recorder) return;
  try {
    recorder->Flush();
    const bool stopped = monitor->budget_spent || StopRequested();
    recorder->SetState("status", StopRequested()
                                     ? "interrupted"
                                     : (monitor->budget_spent ? "budget-spent" : "complete"));
    const CaseRecorder::Statistics stats = recorder->statistics();
    result->summary["recorder"] = {{"cases", stats.cases},
                                   {"duplicates", stats.duplicates},
                                   {"transactions", stats.transactions},
                                   {"checkpoints", stats.checkpoints},
                                   {"writer_cpu_s", stats.writer_cpu_s},
                                   {"render_s", stats.render_s}};
    nlohmann::json summary = result->summary;
    summary["stopped"] = stopped;
    recorder->SetState("summary", summary.dump());
  } catch (const UserError& error) {
    // The study's result is complete; only the record of it is not. Report
    // both rather than lose the result.
    std::fprintf(stderr, "[railopt] error: %s\n", error.what());
    result->summary["recorder_error"] = error.what();
  }
}

DesignStudy LoadDesignStudy(const std::string& path, const std::vector<Assignment>& overrides,
                            const std::set<std::string>& extra_study_keys) {
  const toml::table root = ParseTomlFile(path);
  const toml::table& study = StudyTable(path, root);
  std::set<std::string> allowed = {"kind", "model", "set", "name", "description"};
  allowed.insert(extra_study_keys.begin(), extra_study_keys.end());
  CheckKeys(path, study, "study.", allowed);
  DesignStudy design;
  design.path = path;
  design.model_study =
      LoadModelStudy(RelativeTo(path, GetString(path, study, "model", "study.", true)));
  if (const toml::node* set = study.get("set"))
    design.set = InlineAssignments(path, *set, "study.set");
  design.set.insert(design.set.end(), overrides.begin(), overrides.end());
  const auto* variables = root["variables"].as_array();
  if (variables == nullptr || variables->empty()) {
    throw UserError(SourceLocation{path, 0}, "variables", "the study needs [[variables]]");
  }
  std::vector<optim::Variable> list;
  for (size_t i = 0; i < variables->size(); ++i) {
    list.push_back(ParseVariable(path, (*variables)[i], i, nullptr));
  }
  design.space = optim::DesignSpace(std::move(list));
  // Check keys and bounds against the model before anything runs.
  const ResolvedModel resolved = ResolveDesign(design);
  design.space.Validate(resolved.model->schema());
  return design;
}

CaseResult DesignCase(const std::string& name, const optim::DesignSpace& space,
                      const std::vector<double>& values, const optim::FitnessResult& fitness,
                      const std::string& model_name) {
  CaseResult c;
  c.name = name;
  c.model_name = model_name;
  for (size_t i = 0; i < space.size(); ++i)
    c.inputs.emplace_back(space.variables()[i].key, values[i]);
  if (fitness.ok) {
    c.evaluation.metrics = fitness.metrics;
  } else {
    c.evaluation = Evaluation::Failure(fitness.status, fitness.reason);
  }
  return c;
}

std::vector<optim::ObjectiveTerm> ParseObjectiveTerms(const std::string& path,
                                                      const toml::table& objective) {
  CheckKeys(path, objective, "objective.", {"terms"});
  const auto* term_list = objective["terms"].as_array();
  if (term_list == nullptr || term_list->empty()) {
    throw UserError(Where(path, objective), "objective.terms", "expected a non-empty array");
  }
  std::vector<optim::ObjectiveTerm> terms;
  for (size_t i = 0; i < term_list->size(); ++i) {
    const std::string context = "objective.terms[" + std::to_string(i) + "].";
    const auto* t = (*term_list)[i].as_table();
    if (t == nullptr) throw UserError(Where(path, (*term_list)[i]), context, "expected a table");
    CheckKeys(path, *t, context, {"metric", "weight", "scale"});
    terms.push_back({GetString(path, *t, "metric", context, true),
                     GetNumber(path, *t, "weight", context, false, 1.0),
                     GetNumber(path, *t, "scale", context, false, 1.0), Where(path, *t)});
  }
  return terms;
}

std::vector<optim::MetricConstraint> ParseConstraints(const std::string& path,
                                                      const toml::table& root) {
  std::vector<optim::MetricConstraint> constraints;
  const toml::node* list_node = root.get("constraints");
  if (list_node == nullptr) return constraints;
  const auto* list = list_node->as_array();
  if (list == nullptr)
    throw UserError(Where(path, *list_node), "constraints", "expected [[constraints]]");
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string context = "constraints[" + std::to_string(i) + "].";
    const auto* c = (*list)[i].as_table();
    if (c == nullptr) throw UserError(Where(path, (*list)[i]), context, "expected a table");
    CheckKeys(path, *c, context, {"metric", "max", "min"});
    const bool has_max = c->get("max") != nullptr, has_min = c->get("min") != nullptr;
    if (has_max == has_min)
      throw UserError(Where(path, *c), context, "give exactly one of max or min");
    optim::MetricConstraint constraint;
    constraint.metric = GetString(path, *c, "metric", context, true);
    constraint.sense =
        has_max ? optim::MetricConstraint::Sense::kMax : optim::MetricConstraint::Sense::kMin;
    constraint.bound = GetNumber(path, *c, has_max ? "max" : "min", context, true);
    constraint.where = Where(path, *c);
    constraints.push_back(constraint);
  }
  return constraints;
}

StudyResult RunOptimize(const std::string& path, const RunOptions& options) {
  const DesignStudy design = LoadDesignStudy(path, options.overrides, {"max_wall_time_s"});
  const toml::table root = ParseTomlFile(path);
  CheckKeys(path, root, "", {"study", "variables", "objective", "constraints", "optimizer"});

  const auto* objective = root["objective"].as_table();
  if (objective == nullptr)
    throw UserError(SourceLocation{path, 0}, "objective", "missing [objective]");
  const std::vector<optim::ObjectiveTerm> terms = ParseObjectiveTerms(path, *objective);
  const std::vector<optim::MetricConstraint> constraints = ParseConstraints(path, root);
  optim::OptimizerOptions optimizer;
  if (const auto* o = root["optimizer"].as_table()) {
    CheckKeys(path, *o, "optimizer.",
              {"algorithm", "starts", "seed", "max_evaluations", "xtol_rel", "ftol_rel",
               "constraint_tolerance", "finite_difference_step", "penalty"});
    optimizer.algorithm =
        GetString(path, *o, "algorithm", "optimizer.", false, optimizer.algorithm);
    optimizer.starts = static_cast<int>(GetInteger(path, *o, "starts", "optimizer.", false, 1));
    optimizer.seed =
        static_cast<std::uint64_t>(GetInteger(path, *o, "seed", "optimizer.", false, 1));
    optimizer.max_evaluations =
        static_cast<int>(GetInteger(path, *o, "max_evaluations", "optimizer.", false, 2000));
    optimizer.xtol_rel = GetNumber(path, *o, "xtol_rel", "optimizer.", false, optimizer.xtol_rel);
    optimizer.ftol_rel = GetNumber(path, *o, "ftol_rel", "optimizer.", false, optimizer.ftol_rel);
    optimizer.constraint_tolerance = GetNumber(path, *o, "constraint_tolerance", "optimizer.",
                                               false, optimizer.constraint_tolerance);
    optimizer.finite_difference_step = GetNumber(path, *o, "finite_difference_step", "optimizer.",
                                                 false, optimizer.finite_difference_step);
    optimizer.penalty = GetNumber(path, *o, "penalty", "optimizer.", false, optimizer.penalty);
  }
  optimizer.threads = options.threads;
  std::string error;
  if (!optimizer.IsValid(&error)) {
    throw UserError(
        SourceLocation{path, static_cast<int>(root["optimizer"].node()
                                                  ? root["optimizer"].node()->source().begin.line
                                                  : 0)},
        "optimizer", error);
  }

  ResolvedModel resolved = Resolve(design.model_study, design.set);
  const std::string model_name(resolved.model->name());
  const ParameterSet base = resolved.parameters;
  optim::ModelProblem problem(std::move(resolved.model), base, design.space, terms, constraints);
  StudyRecording recording = OpenRecording(
      path, "optimize", options, optimizer.seed, optimizer.max_evaluations,
      GetNumber(path, *root["study"].as_table(), "max_wall_time_s", "study.", false, 0.0));
  RecordingProblem recorded(problem.Clone(), &design.space, recording.monitor.get());
  const auto summary = optim::Minimize(recorded, optimizer);

  StudyResult result;
  result.path = path;
  result.kind = "optimize";
  result.name = design.model_study.name + "-optimize";
  if (const auto* study = root["study"].as_table()) {
    result.name = GetString(path, *study, "name", "study.", false,
                            std::filesystem::path(path).stem().string());
  }
  const auto best_values = design.space.FromUnit(summary.best_x);
  result.cases.push_back(DesignCase("best", design.space, best_values, summary.best, model_name));
  for (const auto& run : summary.starts) {
    result.cases.push_back(DesignCase("start-" + std::to_string(run.index), design.space,
                                      design.space.FromUnit(run.best_x), run.best, model_name));
  }
  result.goal_met = summary.found_feasible;
  result.summary = {{"evaluations", summary.evaluations},
                    {"failed_evaluations", summary.failed_evaluations},
                    {"termination", optim::ToString(summary.termination)},
                    {"message", summary.message},
                    {"algorithm", summary.algorithm},
                    {"objective", summary.best.ok ? nlohmann::json(summary.best.objective)
                                                  : nlohmann::json(nullptr)},
                    {"constraint_violation", std::isfinite(summary.best.Violation())
                                                 ? nlohmann::json(summary.best.Violation())
                                                 : nlohmann::json(nullptr)},
                    {"optimizer_wall_time_s", summary.wall_time_s}};
  result.summary["replayed_evaluations"] = recording.monitor->replayed.load();
  if (recording.monitor->budget_spent) result.summary["termination"] = "wall-time-budget";
  if (StopRequested()) result.summary["termination"] = "interrupted";
  recording.Finish(&result);
  if (options.show_progress) std::fprintf(stderr, "%s\n", summary.FullReport().c_str());
  return result;
}

StudyResult RunSweep(const std::string& path, const RunOptions& options) {
  const toml::table root = ParseTomlFile(path);
  CheckKeys(path, root, "", {"study", "variables", "sweep"});
  const DesignStudy design = LoadDesignStudy(path, options.overrides, {"max_wall_time_s"});
  std::vector<size_t> levels;
  const auto* variables = root["variables"].as_array();
  for (size_t i = 0; i < variables->size(); ++i) ParseVariable(path, (*variables)[i], i, &levels);
  std::string method = "grid";
  std::int64_t samples = 100;
  std::int64_t seed = 1;
  if (const auto* s = root["sweep"].as_table()) {
    CheckKeys(path, *s, "sweep.", {"method", "samples", "seed"});
    method = GetString(path, *s, "method", "sweep.", false, method);
    samples = GetInteger(path, *s, "samples", "sweep.", false, samples);
    seed = GetInteger(path, *s, "seed", "sweep.", false, seed);
    if (samples < 1) throw UserError(Where(path, *s), "sweep.samples", "samples must be >= 1");
  }
  std::vector<std::vector<double>> points;
  if (method == "grid") {
    points = optim::Grid(levels);
  } else if (method == "lhs") {
    points = optim::LatinHypercube(static_cast<size_t>(samples), design.space.size(),
                                   static_cast<std::uint64_t>(seed));
  } else {
    throw UserError(SourceLocation{path, 0}, "sweep.method",
                    "expected \"grid\" or \"lhs\", got \"" + method + "\"");
  }
  ResolvedModel resolved = Resolve(design.model_study, design.set);
  const std::string model_name(resolved.model->name());
  const ParameterSet base = resolved.parameters;
  // The sweep's "objective" is irrelevant: every metric is reported.
  const std::string any_metric = resolved.model->metric_names().front();
  optim::ModelProblem problem(std::move(resolved.model), base, design.space,
                              {{any_metric, 1.0, 1.0, {}}}, {});
  const auto start = std::chrono::steady_clock::now();
  StudyRecording recording = OpenRecording(
      path, "sweep", options, static_cast<std::uint64_t>(seed), static_cast<long>(points.size()),
      GetNumber(path, *root["study"].as_table(), "max_wall_time_s", "study.", false, 0.0));
  RecordingProblem recorded(problem.Clone(), &design.space, recording.monitor.get());
  const auto fitness = optim::BatchEvaluator(recorded, options.threads).Evaluate(points);
  StudyResult result;
  result.path = path;
  result.kind = "sweep";
  result.name = std::filesystem::path(path).stem().string();
  int failed = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "case-%05zu", i);
    result.cases.push_back(
        DesignCase(name, design.space, design.space.FromUnit(points[i]), fitness[i], model_name));
    failed += fitness[i].ok ? 0 : 1;
  }
  result.summary = {
      {"evaluations", points.size()},
      {"failed_evaluations", failed},
      {"method", method},
      {"sweep_wall_time_s",
       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()},
      {"replayed_evaluations", recording.monitor->replayed.load()}};
  recording.Finish(&result);
  return result;
}

}  // namespace railopt::runner
