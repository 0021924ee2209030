#include <railopt/runner/study/run.h>

#include <chrono>
#include <cmath>
#include <limits>

#include <railopt/runner/study/study_kind.h>
#include <railopt/runner/study/study_overrides.h>

namespace railopt::runner {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

CaseResult EvaluateCase(const std::string& name, const ResolvedModel& resolved,
                        const RunOptions& options) {
  return EvaluateCase(name, *resolved.model, resolved.parameters, options);
}

CaseResult EvaluateCase(const std::string& name, const Model& model, const ParameterSet& parameters,
                        const RunOptions& options) {
  CaseResult result;
  result.name = name;
  result.model_name = std::string(model.name());
  for (const auto& spec : model.schema().specs()) {
    result.inputs.emplace_back(spec.key, parameters.Value(spec.key));
  }
  EvaluationOptions evaluation_options;
  evaluation_options.record_tables = options.record_tables;
  const auto start = std::chrono::steady_clock::now();
  result.evaluation = model.Evaluate(parameters, evaluation_options);
  result.wall_time_s = Seconds(start);
  std::string bad;
  if (result.evaluation.ok() && !result.evaluation.metrics.AllFinite(&bad)) {
    result.evaluation =
        Evaluation::Failure(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");
  }
  return result;
}

bool StudyResult::success() const {
  if (!goal_met) return false;
  // Failed points of a sweep, or of an optimizer's exploration, are results.
  if (kind != nullptr && kind->is_design_study()) return true;
  for (const auto& c : cases) {
    if (!c.evaluation.ok()) return false;
  }
  return kind_result == nullptr || kind_result->success();
}

bool StudyResult::record_complete() const { return recorder_error.empty(); }

std::string StudyResult::kind_name() const {
  return kind != nullptr ? std::string(kind->name()) : std::string();
}

ExitCode StudyExitCode(const StudyResult& result, bool interrupted) {
  if (interrupted) return kExitInterrupted;
  if (!result.record_complete()) return kExitRecordIncomplete;
  return result.success() ? kExitSuccess : kExitFailedCase;
}

StudyResult RunStudy(const std::string& path, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const StudySource source = ReadStudySource(path);
  const RunOptions split = WithStudyOverrides(source, options);
  const std::unique_ptr<StudySpec> spec = ParseStudy(source, split);
  StudyResult result = spec->kind->Run(*spec, split);
  result.kind = spec->kind;
  result.path = spec->source.path;
  if (result.name.empty()) result.name = spec->name;
  if (result.title.empty()) result.title = spec->title;
  result.wall_time_s = Seconds(start);
  return result;
}

}  // namespace railopt::runner
