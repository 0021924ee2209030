// Kind "sensitivity": Sobol indices or Morris elementary effects of a model's
// metrics to uncertain inputs, and the metrics' statistics under them
// (include/railopt/runner/kinds/sensitivity/sensitivity_study.h, docs/sensitivity.md). Every sample
// is one evaluation of the batch evaluator, recorded and resumable like any design study's.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/kinds/sensitivity/sensitivity_study.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

class SensitivityKind final : public TypedStudyKind<SensitivitySpec> {
 public:
  std::string_view name() const override { return "sensitivity"; }
  std::string_view description() const override {
    return "Sobol indices or Morris screening of metrics to uncertain inputs";
  }
  bool is_design_study() const override { return true; }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    const toml::table root = ParseStudyRoot(source, options);
    auto spec = std::make_unique<SensitivitySpec>();
    ParseSensitivity(source, root, options, spec.get());
    spec->name = GetString(source.path, *root["study"].as_table(), "name", "study.", false,
                           std::filesystem::path(source.path).stem().string());
    return spec;
  }

  StudyResult RunSpec(const SensitivitySpec& spec, const RunOptions& options) const override {
    const DesignStudy& design = spec.study;
    const auto start = std::chrono::steady_clock::now();
    const ResolvedModel resolved = Resolve(design.model_study, design.set);
    const std::string model_name(resolved.model->name());
    const SensitivityPoints points = MakeSensitivityPoints(spec);
    const auto problem = optim::ModelProblem::MetricsOnly(resolved.model->Clone(),
                                                          resolved.parameters, design.space);
    StudyRecording recording =
        OpenRecording(spec, options, spec.seed, static_cast<long>(points.values.size()));
    RecordingProblem recorded(problem->Clone(), &design.space, recording.monitor.get());
    const auto results = optim::BatchEvaluator(recorded, options.threads).Evaluate(points.values);

    StudyResult result;
    result.cases.push_back(
        DesignCase("nominal", design.space, points.values.back(), results.back(), model_name));
    const bool sobol = spec.method == SensitivitySpec::Method::kSobol;
    nlohmann::json summary = {{"method", sobol ? "sobol" : "morris"},
                              {"samples", spec.samples},
                              {"seed", spec.seed},
                              {"bootstrap", spec.bootstrap.resamples},
                              {"confidence", spec.bootstrap.confidence},
                              {"inputs", SensitivityInputsJson(spec)},
                              {"metrics", spec.metrics}};
    if (!sobol) summary["levels"] = spec.levels;
    long evaluated = 0, failed = 0;
    for (const auto& r : results) {
      evaluated += r.evaluated() ? 1 : 0;
      failed += r.evaluated() && !r.ok() ? 1 : 0;
    }
    summary["evaluations"] = evaluated;
    summary["failed_evaluations"] = failed;
    const bool complete = !optim::BatchEvaluator::AnySkipped(results);
    summary["termination"] = StopReason(*recording.monitor, complete ? "complete" : "stopped");
    if (complete) {
      summary.update(SensitivityEstimates(spec, points, results, options.threads));
    } else {
      summary["message"] =
          "the study stopped before every sample was evaluated: no estimates "
          "(railopt resume DIR completes it)";
    }
    result.goal_met = complete;
    summary["replayed_evaluations"] = recording.monitor->replayed.load();
    summary["sensitivity_wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.summary = std::move(summary);
    recording.Finish(&result);
    return result;
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeSensitivityReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(SensitivityKind);

}  // namespace railopt::runner
