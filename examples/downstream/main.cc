// A downstream program built against an installed railopt (CMakeLists.txt):
// it evaluates the vehicle model of a model study file, then runs an optimize
// study, through the library alone.
//
//   railopt_downstream VEHICLE_STUDY OPTIMIZE_STUDY [KEY=VALUE ...]
//
// KEY=VALUE are model parameter overrides, as `railopt run --set` takes them,
// applied to both studies.
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/model/model.h>
#include <railopt/model/parameter.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>

namespace {

namespace runner = railopt::runner;

// The metric printed from the evaluation: the front passenger's ride, what
// studies/optimize-gains.toml minimizes.
constexpr char kMetric[] = "rms_front_accel_g";

// Evaluates the model of one model study (kind "evaluate") and prints kMetric.
// Returns false when the evaluation failed.
bool EvaluateVehicle(const std::string& path, const std::vector<runner::Assignment>& overrides) {
  const runner::ModelStudy study = runner::LoadModelStudy(path);
  // Resolve() checks every value against the model's schema and then the values
  // against each other (Model::Validate), which Evaluate() assumes was done.
  const runner::ResolvedModel resolved = runner::Resolve(study, overrides);
  const railopt::Evaluation evaluation =
      resolved.model->Evaluate(resolved.parameters, railopt::EvaluationOptions{});
  // A numerical failure (an unstable design, say) is a status, not an exception.
  if (!evaluation.ok()) {
    std::fprintf(stderr, "evaluation failed (%s): %s\n", railopt::ToString(evaluation.status),
                 evaluation.reason.c_str());
    return false;
  }
  const double* value = evaluation.metrics.Find(kMetric);
  if (value == nullptr) {
    std::fprintf(stderr, "model '%s' reports no metric %s\n", study.model_name.c_str(), kMetric);
    return false;
  }
  std::printf("model %s: %s = %.9g\n", study.model_name.c_str(), kMetric, *value);
  return true;
}

// Runs an optimize study and prints its summary. Returns false when it did not
// reach its goal (no feasible design) or a case failed.
bool RunOptimize(const std::string& path, const std::vector<runner::Assignment>& overrides) {
  runner::RunOptions options;
  options.overrides = overrides;
  // The optimizer's progress lines and report go to stderr; the summary below
  // is this program's output.
  options.show_progress = false;
  const runner::StudyResult result = runner::RunStudy(path, options);
  std::printf("study %s (kind %s): %zu cases, goal %s\n", result.name.c_str(),
              result.kind_name().c_str(), result.cases.size(), result.goal_met ? "met" : "not met");
  std::printf("summary: %s\n", result.summary->dump().c_str());
  // The optimize kind lists the best design first.
  if (!result.cases.empty()) {
    const runner::CaseResult& best = result.cases.front();
    for (const auto& [key, value] : best.inputs) {
      std::printf("%s: %s = %s\n", best.name.c_str(), key.c_str(),
                  railopt::ToString(value).c_str());
    }
  }
  return result.success();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s VEHICLE_STUDY OPTIMIZE_STUDY [KEY=VALUE ...]\n", argv[0]);
    return runner::kExitBadInput;
  }
  try {
    std::vector<runner::Assignment> overrides;
    for (int i = 3; i < argc; ++i) overrides.push_back(runner::ParseOverride(argv[i]));
    if (!EvaluateVehicle(argv[1], overrides)) return runner::kExitFailedCase;
    if (!RunOptimize(argv[2], overrides)) return runner::kExitFailedCase;
    return runner::kExitSuccess;
  } catch (const railopt::UserError& error) {
    // Bad input: what() names the file, line and key.
    std::fprintf(stderr, "error: %s\n", error.what());
    return runner::kExitBadInput;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "unexpected error: %s\n", error.what());
    return runner::kExitUnexpected;
  }
}
