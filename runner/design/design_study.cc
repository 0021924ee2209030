#include <railopt/runner/design/design_study.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/optimizer.h>
#include <railopt/runner/base/version_info.h>
#include <railopt/runner/design/study_scenarios.h>
#include <railopt/runner/study/input_files.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/toml_util.h>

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

}  // namespace

namespace {

// A resumed study's recorder, refused when the study file or any input file
// changed since the run started; its recorded cases become the replay. The
// checks read the database first, so that a refused resume leaves it as it
// was (opening the recorder migrates an older schema, docs/recorder.md).
std::unique_ptr<CaseRecorder> ReopenRecorder(const StudySpec& spec, const std::string& directory,
                                             bool show_progress, StudyMonitor* monitor) {
  {
    const auto reader = CaseReader::Open(directory);
    const std::string recorded_hash = reader->metadata().study_hash;
    if (recorded_hash != ContentHash(spec.source.text)) {
      throw UserError(SourceLocation{spec.source.path, 0}, "",
                      "the study file changed since the run in " + directory +
                          " started; resume needs the same file (recorded hash " + recorded_hash +
                          ")");
    }
    if (const auto recorded = reader->State("input_files"); recorded && spec.design()) {
      CheckInputFilesUnchanged(
          *recorded, StudyInputFiles(spec.design()->model_study, spec.design()->set), directory);
    }
  }
  auto recorder = CaseRecorder::OpenForResume(directory);
  // The replay answers a point with the record's outcome (FromRecord): its
  // point is the key, and its inputs are not read again.
  recorder->ForEachRecordedCase([monitor](RecordedCase&& c) {
    std::string key = PointKey(c.point);
    c.point = {};
    c.inputs = {};
    monitor->replay.emplace(std::move(key), std::move(c));
  });
  if (show_progress) {
    std::fprintf(stderr, "[railopt] resuming: %zu evaluations recorded in %s\n",
                 monitor->replay.size(), directory.c_str());
  }
  return recorder;
}

std::unique_ptr<CaseRecorder> CreateRecorder(const StudySpec& spec, const RunOptions& options,
                                             std::uint64_t seed) {
  RecorderMetadata meta;
  meta.study_path = std::filesystem::absolute(spec.source.path).lexically_normal().string();
  meta.study_text = spec.source.text;
  meta.study_hash = ContentHash(spec.source.text);
  meta.code_version = VersionString();
  meta.kind = std::string(spec.kind->name());
  for (const auto& o : options.override_texts) meta.overrides += o + "\n";
  meta.seed = seed;
  meta.threads = options.threads;
  // Read before the folder is created: an unreadable input leaves nothing behind.
  const std::string inputs =
      spec.design()
          ? InputFilesJson(StudyInputFiles(spec.design()->model_study, spec.design()->set))
          : "";
  auto recorder = CaseRecorder::Create(options.out_dir, meta, options.overwrite);
  if (!inputs.empty()) recorder->SetState("input_files", inputs);
  return recorder;
}

}  // namespace

StudyRecording OpenRecording(const StudySpec& spec, const RunOptions& options, std::uint64_t seed,
                             long expected_total) {
  const double study_wall_time_s = spec.design() ? spec.design()->max_wall_time_s : 0.0;
  StudyRecording recording;
  recording.monitor = std::make_unique<StudyMonitor>();
  StudyMonitor& monitor = *recording.monitor;
  monitor.expected_total = expected_total;
  monitor.max_wall_time_s =
      options.max_wall_time_s > 0.0 ? options.max_wall_time_s : study_wall_time_s;
  if (spec.design()) monitor.evaluation_timeout_s = spec.design()->evaluation_timeout_s;
  monitor.show_progress = options.show_progress;
  if (options.out_dir.empty()) return recording;
  recording.recorder = options.resume
                           ? ReopenRecorder(spec, options.out_dir, options.show_progress, &monitor)
                           : CreateRecorder(spec, options, seed);
  recording.recorder->SetState("status", ToString(StudyStatus::kRunning));
  // This run's start, the cases recorded before it and its budgets: the rate
  // and ETA `railopt serve` shows (docs/dashboard.md).
  const double now_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  recording.recorder->SetState("run", nlohmann::json{{"started_at_unix_s", now_s},
                                                     {"cases_at_start", monitor.replay.size()},
                                                     {"expected_evaluations", expected_total},
                                                     {"max_wall_time_s", monitor.max_wall_time_s}}
                                          .dump());
  monitor.recorder = recording.recorder.get();
  return recording;
}

std::optional<StudyStatus> RunnerStop(const StudyMonitor& monitor) {
  if (StopRequested()) return StudyStatus::kInterrupted;
  if (monitor.budget_spent) return StudyStatus::kBudgetSpent;
  return std::nullopt;
}

std::string StopReason(const StudyMonitor& monitor, const std::string& driver_termination) {
  const std::optional<StudyStatus> stop = RunnerStop(monitor);
  return stop ? StopTermination(*stop) : driver_termination;
}

void StudyRecording::Finish(StudyResult* result) {
  if (!recorder) return;
  try {
    recorder->Flush();
    const std::optional<StudyStatus> stop = RunnerStop(*monitor);
    const bool stopped = stop.has_value();
    recorder->SetState("status", ToString(stop.value_or(StudyStatus::kComplete)));
    result->record = recorder->statistics();
    nlohmann::json summary = *result->summary;
    summary["recorder"] = RecordJson(*result->record);
    summary["stopped"] = stopped;
    recorder->SetState("summary", summary.dump());
  } catch (const UserError& error) {
    // The study's result is complete; only the record of it is not. Report
    // both rather than lose the result.
    std::fprintf(stderr, "[railopt] error: %s\n", error.what());
    result->recorder_error = error.what();
  }
}

DesignStudy LoadDesignStudy(const StudySource& source, const toml::table& root,
                            const std::vector<Assignment>& overrides) {
  DesignStudy design = LoadStudyModel(source, root, overrides);
  const std::string& path = source.path;
  const auto* variables = root["variables"].as_array();
  if (variables == nullptr || variables->empty()) {
    throw UserError(SourceLocation{path, 0}, "variables", "the study needs [[variables]]");
  }
  std::vector<optim::Variable> list;
  for (size_t i = 0; i < variables->size(); ++i) {
    list.push_back(ParseVariable(path, (*variables)[i], i, &design.levels));
  }
  design.space = optim::DesignSpace(std::move(list));
  // Check keys and bounds against the model before anything runs.
  const ResolvedModel resolved = ResolveDesign(design);
  design.space.Validate(resolved.model->schema());
  design.scenarios = ParseScenarios(path, root, resolved, design);
  return design;
}

DesignStudy LoadStudyModel(const StudySource& source, const toml::table& root,
                           const std::vector<Assignment>& overrides) {
  const std::string& path = source.path;
  const toml::table& study = StudyTable(path, root);
  CheckKeys(
      path, study, "study.",
      {"kind", "model", "set", "name", "description", "max_wall_time_s", "evaluation_timeout_s"});
  DesignStudy design;
  design.path = path;
  design.model_study =
      LoadModelStudy(RelativeTo(path, GetString(path, study, "model", "study.", true)));
  if (const toml::node* set = study.get("set"))
    design.set = InlineAssignments(path, *set, "study.set");
  design.set.insert(design.set.end(), overrides.begin(), overrides.end());
  design.max_wall_time_s = GetNumber(path, study, "max_wall_time_s", "study.", false, 0.0);
  design.evaluation_timeout_s =
      GetNumber(path, study, "evaluation_timeout_s", "study.", false, 0.0);
  if (study.contains("evaluation_timeout_s") && !(design.evaluation_timeout_s > 0.0)) {
    throw UserError(Where(path, *study.get("evaluation_timeout_s")), "study.evaluation_timeout_s",
                    "must be > 0 s (leave it out for no limit)");
  }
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
  c.evaluation = fitness.ToEvaluation();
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
  for (const auto& [c, context] : ArrayOfTables(path, root, "constraints")) {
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

}  // namespace railopt::runner
