// Kind "sweep": every point of a grid or a Latin hypercube over the design
// space, evaluated and recorded (docs/optimization.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <span>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/design/study_scenarios.h>
#include <railopt/runner/design/verify_study.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

// [sweep] method: every point of a grid, or a Latin hypercube's samples.
enum class SweepMethod { kGrid, kLhs };
constexpr EnumName<SweepMethod> kSweepMethodNames[] = {{SweepMethod::kGrid, "grid"},
                                                       {SweepMethod::kLhs, "lhs"}};
constexpr std::span<const EnumName<SweepMethod>> EnumNames(SweepMethod) {
  return kSweepMethodNames;
}

struct SweepSpec final : DesignStudySpec {
  SweepMethod method = SweepMethod::kGrid;
  std::uint64_t seed = 1;
  std::vector<std::vector<double>> points;  // unit coordinates, in evaluation order
};

// The typed summary of a sweep, serialized here only.
struct SweepSummary {
  size_t evaluations = 0;
  int failed_evaluations = 0;
  SweepMethod method = SweepMethod::kGrid;
  double sweep_wall_time_s = 0.0;
  long replayed_evaluations = 0;

  nlohmann::json ToJson() const {
    return {{"evaluations", evaluations},
            {"failed_evaluations", failed_evaluations},
            {"method", EnumToName(kSweepMethodNames, method)},
            {"sweep_wall_time_s", sweep_wall_time_s},
            {"replayed_evaluations", replayed_evaluations}};
  }
};

// The most points a sweep may have. The points are built when the study is
// parsed, so a mistyped levels or samples (5555555555 for 5) must be refused
// there, not exhaust the memory; a million evaluations is far beyond any
// study this engine runs.
constexpr std::int64_t kMaxSweepPoints = 1'000'000;

// Refuses a grid of more than kMaxSweepPoints points, at the variable whose
// levels take it there.
void CheckGridSize(const DesignStudy& study) {
  RAILOPT_CHECK(study.levels.size() == study.space.size(), "a grid level count per variable");
  std::int64_t points = 1;
  for (size_t i = 0; i < study.levels.size(); ++i) {
    const auto levels = static_cast<std::int64_t>(study.levels[i]);
    if (levels > kMaxSweepPoints / points) {
      const optim::Variable& variable = study.space.variables()[i];
      throw UserError(variable.where, "variables.levels",
                      "the grid has more than " + std::to_string(kMaxSweepPoints) +
                          " points from here on (" + variable.key + ": " + std::to_string(levels) +
                          " levels)");
    }
    points *= levels;
  }
}

void ParseSampling(const std::string& path, const toml::table& root, SweepSpec* spec) {
  std::int64_t samples = 100;
  std::int64_t seed = 1;
  if (const auto* s = root["sweep"].as_table()) {
    CheckKeys(path, *s, "sweep.", {"method", "samples", "seed"});
    spec->method = GetChoice(path, *s, "method", "sweep.", spec->method);
    samples = GetInteger(path, *s, "samples", "sweep.", false, samples);
    seed = GetInteger(path, *s, "seed", "sweep.", false, seed);
    if (samples < 1 || samples > kMaxSweepPoints) {
      throw UserError(Where(path, *s), "sweep.samples",
                      "samples must be in [1, " + std::to_string(kMaxSweepPoints) + "]");
    }
  }
  spec->seed = static_cast<std::uint64_t>(seed);
  if (spec->method == SweepMethod::kGrid) {
    CheckGridSize(spec->study);
    spec->points = optim::Grid(spec->study.levels);
  } else {
    spec->points =
        optim::LatinHypercube(static_cast<size_t>(samples), spec->study.space.size(), spec->seed);
  }
}

class SweepKind final : public TypedStudyKind<SweepSpec> {
 public:
  std::string_view name() const override { return "sweep"; }
  std::string_view description() const override {
    return "a grid or Latin hypercube over the design space";
  }
  bool is_design_study() const override { return true; }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    const toml::table root = ParseStudyRoot(source, options);
    RejectVerify(source.path, root, name());
    CheckKeys(source.path, root, "", {"study", "variables", "sweep", "scenarios"});
    auto spec = std::make_unique<SweepSpec>();
    spec->study = LoadDesignStudy(source, root, options.overrides);
    ParseSampling(source.path, root, spec.get());
    // A sweep is named by its file.
    spec->name = std::filesystem::path(source.path).stem().string();
    return spec;
  }

  StudyResult RunSpec(const SweepSpec& spec, const RunOptions& options) const override {
    const DesignStudy& design = spec.study;
    const ResolvedModel resolved = Resolve(design.model_study, design.set);
    const std::string model_name(resolved.model->name());
    // No goals: every metric is reported.
    const auto problem = MakeDesignProblem(design, resolved, {}, options.threads);
    const auto start = std::chrono::steady_clock::now();
    StudyRecording recording =
        OpenRecording(spec, options, spec.seed, static_cast<long>(spec.points.size()));
    RecordingProblem recorded(problem->Clone(), &design.space, recording.monitor.get());
    const auto fitness = optim::BatchEvaluator(recorded, options.threads).Evaluate(spec.points);
    StudyResult result;
    SweepSummary summary;
    for (size_t i = 0; i < spec.points.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "case-%05zu", i);
      result.cases.push_back(DesignCase(name, design.space, design.space.FromUnit(spec.points[i]),
                                        fitness[i], model_name));
      summary.failed_evaluations += fitness[i].ok() ? 0 : 1;
    }
    summary.evaluations = spec.points.size();
    summary.method = spec.method;
    summary.sweep_wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary.replayed_evaluations = recording.monitor->replayed.load();
    result.summary = summary.ToJson();
    recording.Finish(&result);
    return result;
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeSweepReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(SweepKind);

}  // namespace railopt::runner
