// Kind "optimize": a weighted objective of model metrics under metric
// constraints, minimized over the design space by NLopt or Ipopt
// (docs/optimization.md).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <railopt/optim/optimizer.h>
#include <railopt/runner/design/computed_metrics.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/design/step_check.h>
#include <railopt/runner/design/study_scenarios.h>
#include <railopt/runner/design/verify_study.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

struct OptimizeSpec final : DesignStudySpec {
  optim::OptimizerOptions optimizer;
  std::optional<VerifySpec> verify;
  std::optional<StepCheckSpec> step_check;
};

optim::OptimizerOptions ParseOptimizer(const std::string& path, const toml::table& root) {
  optim::OptimizerOptions optimizer;
  if (const auto* o = root["optimizer"].as_table()) {
    CheckKeys(path, *o, "optimizer.",
              {"algorithm", "starts", "seed", "max_evaluations", "xtol_rel", "ftol_rel",
               "constraint_tolerance", "finite_difference_step", "penalty"});
    const std::string c = "optimizer.";
    optimizer.algorithm = GetString(path, *o, "algorithm", c, false, optimizer.algorithm);
    optimizer.starts = static_cast<int>(GetInteger(path, *o, "starts", c, false, 1));
    optimizer.seed = static_cast<std::uint64_t>(GetInteger(path, *o, "seed", c, false, 1));
    optimizer.max_evaluations =
        static_cast<int>(GetInteger(path, *o, "max_evaluations", c, false, 2000));
    optimizer.xtol_rel = GetNumber(path, *o, "xtol_rel", c, false, optimizer.xtol_rel);
    optimizer.ftol_rel = GetNumber(path, *o, "ftol_rel", c, false, optimizer.ftol_rel);
    optimizer.constraint_tolerance =
        GetNumber(path, *o, "constraint_tolerance", c, false, optimizer.constraint_tolerance);
    optimizer.finite_difference_step =
        GetNumber(path, *o, "finite_difference_step", c, false, optimizer.finite_difference_step);
    optimizer.penalty = GetNumber(path, *o, "penalty", c, false, optimizer.penalty);
  }
  return optimizer;
}

// The typed summary of an optimize study, serialized here only.
struct OptimizeSummary {
  optim::OptimizationSummary run;
  long replayed_evaluations = 0;
  std::string termination;  // the driver's, or the runner's stop reason

  nlohmann::json ToJson() const {
    const double violation = run.best.Violation();
    return {{"evaluations", run.evaluations},
            {"failed_evaluations", run.failed_evaluations},
            {"termination", termination},
            {"message", run.message},
            {"algorithm", run.algorithm},
            {"objective", run.best.ok() ? nlohmann::json(run.best.objective) : nlohmann::json()},
            {"constraint_violation",
             std::isfinite(violation) ? nlohmann::json(violation) : nlohmann::json()},
            {"optimizer_wall_time_s", run.wall_time_s},
            {"replayed_evaluations", replayed_evaluations}};
  }
};

class OptimizeKind final : public TypedStudyKind<OptimizeSpec> {
 public:
  std::string_view name() const override { return "optimize"; }
  std::string_view description() const override {
    return "a weighted objective under metric constraints (NLopt, Ipopt)";
  }
  bool is_design_study() const override { return true; }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    const std::string& path = source.path;
    const toml::table root = ParseStudyRoot(source, options);
    auto spec = std::make_unique<OptimizeSpec>();
    spec->study = LoadDesignStudy(source, root, options.overrides);
    CheckKeys(path, root, "",
              {"study", "variables", "objective", "constraints", "optimizer", "verify",
               "step_check", "scenarios"});
    const auto* objective = root["objective"].as_table();
    if (objective == nullptr)
      throw UserError(SourceLocation{path, 0}, "objective", "missing [objective]");
    spec->study.terms = ParseObjectiveTerms(path, *objective);
    spec->study.constraints = ParseConstraints(path, root);
    RequireComputedGoals(spec->study, Resolve(spec->study.model_study, spec->study.set),
                         {spec->study.terms, spec->study.constraints, {}});
    spec->optimizer = ParseOptimizer(path, root);
    spec->optimizer.threads = options.threads;
    std::string error;
    if (!spec->optimizer.IsValid(&error)) {
      const toml::node* node = root["optimizer"].node();
      throw UserError(SourceLocation{path, node ? static_cast<int>(node->source().begin.line) : 0},
                      "optimizer", error);
    }
    spec->study.constraint_tolerance = spec->optimizer.constraint_tolerance;
    spec->verify = ParseVerify(path, root, spec->study, false);
    spec->step_check = ParseStepCheck(path, root, spec->study);
    spec->name = GetString(path, *root["study"].as_table(), "name", "study.", false,
                           std::filesystem::path(path).stem().string());
    return spec;
  }

  StudyResult RunSpec(const OptimizeSpec& spec, const RunOptions& options) const override {
    const DesignStudy& design = spec.study;
    const ResolvedModel resolved = Resolve(design.model_study, design.set);
    const std::string model_name(resolved.model->name());
    const nlohmann::json step_check =
        CheckStudyStep(spec.step_check, design, resolved, options.threads);
    const auto problem = MakeDesignProblem(design, resolved, {design.terms, design.constraints, {}},
                                           options.threads);
    StudyRecording recording =
        OpenRecording(spec, options, spec.optimizer.seed, spec.optimizer.max_evaluations);
    RecordingProblem recorded(problem->Clone(), &design.space, recording.monitor.get());
    OptimizeSummary summary;
    summary.run = optim::Minimize(recorded, spec.optimizer);

    StudyResult result;
    const auto& run = summary.run;
    result.cases.push_back(
        DesignCase("best", design.space, design.space.FromUnit(run.best_x), run.best, model_name));
    for (const auto& start : run.starts) {
      result.cases.push_back(DesignCase("start-" + std::to_string(start.index), design.space,
                                        design.space.FromUnit(start.best_x), start.best,
                                        model_name));
    }
    result.goal_met = run.found_feasible;
    summary.replayed_evaluations = recording.monitor->replayed.load();
    summary.termination = StopReason(*recording.monitor, optim::ToString(run.termination));
    result.summary = summary.ToJson();
    if (!step_check.is_null()) (*result.summary)["step_check"] = step_check;
    if (spec.verify) {
      // An optimize study has one answer: "best" and "front" both verify it.
      std::vector<DesignToVerify> designs;
      if (run.found_feasible) designs.push_back({"best", run.best_x, run.best});
      VerifyDesigns(*spec.verify, design, designs, "no feasible design: nothing to verify", options,
                    &recording, &result);
    }
    recording.Finish(&result);
    if (options.show_progress) PrintProgress(run.FullReport());
    return result;
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeOptimizeReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(OptimizeKind);

}  // namespace railopt::runner
