// Kind "pareto": the non-dominated designs of several metric objectives under
// metric constraints, by NSGA-II or the epsilon-constraint method
// (docs/optimization.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <railopt/optim/epsilon_constraint.h>
#include <railopt/optim/nsga2.h>
#include <railopt/optim/optimizer.h>
#include <railopt/runner/design/computed_metrics.h>
#include <railopt/runner/design/design_study.h>
#include <railopt/runner/design/refinement.h>
#include <railopt/runner/design/step_check.h>
#include <railopt/runner/design/study_scenarios.h>
#include <railopt/runner/design/verify_study.h>
#include <railopt/runner/report/kind_report.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

struct ParetoSpec final : DesignStudySpec {
  optim::ParetoMethod method = optim::ParetoMethod::kNsga2;
  optim::Nsga2Options nsga2;
  optim::EpsilonConstraintOptions epsilon;
  std::vector<double> reference;
  SourceLocation objectives_where;
  std::optional<VerifySpec> verify;
  std::optional<StepCheckSpec> step_check;
};

// The typed summary of a pareto study, serialized here only.
struct ParetoStudySummary {
  optim::ParetoSummary run;
  optim::ParetoMethod method = optim::ParetoMethod::kNsga2;
  std::vector<std::string> objectives;
  std::vector<double> reference_point;
  std::optional<std::vector<double>> weighted_objectives;  // the weighted optimum's metrics
  long replayed_evaluations = 0;
  std::string termination;

  nlohmann::json ToJson() const {
    nlohmann::json json = {
        {"evaluations", run.evaluations},
        {"failed_evaluations", run.failed_evaluations},
        {"repeated_evaluations", run.repeated_evaluations},
        {"replayed_evaluations", replayed_evaluations},
        {"method", optim::ToString(method)},
        {"algorithm", run.algorithm},
        {"termination", termination},
        {"message", run.message},
        {"objectives", objectives},
        {"reference_point", reference_point},
        {"hypervolume",
         std::isfinite(run.hypervolume) ? nlohmann::json(run.hypervolume) : nlohmann::json()},
        {"front_size", run.front.size()},
        {"generations", run.generations},
        {"optimizer_wall_time_s", run.wall_time_s}};
    if (weighted_objectives) json["weighted_objectives"] = *weighted_objectives;
    return json;
  }
};

std::vector<double> NumberArray(const std::string& path, const toml::table& table,
                                const std::string& key, const std::string& context) {
  std::vector<double> values;
  const toml::node* node = table.get(key);
  if (node == nullptr) return values;
  const auto* array = node->as_array();
  if (array == nullptr)
    throw UserError(Where(path, *node), context + key, "expected an array of numbers");
  for (const auto& entry : *array) {
    const auto value = entry.value<double>();
    if (!value || !std::isfinite(*value)) {
      throw UserError(Where(path, entry), context + key, "expected finite numbers");
    }
    values.push_back(*value);
  }
  return values;
}

void ParseObjectives(const std::string& path, const toml::table& root, ParetoSpec* spec) {
  const auto* objectives = root["objectives"].as_table();
  if (objectives == nullptr)
    throw UserError(SourceLocation{path, 0}, "objectives", "missing [objectives]");
  CheckKeys(path, *objectives, "objectives.", {"metrics", "reference_point"});
  spec->objectives_where = Where(path, *objectives);
  const auto* list = (*objectives)["metrics"].as_array();
  if (list == nullptr) {
    throw UserError(Where(path, *objectives), "objectives.metrics",
                    "expected an array of metric names");
  }
  for (const auto& entry : *list) {
    const auto* text = entry.as_string();
    if (text == nullptr)
      throw UserError(Where(path, entry), "objectives.metrics", "expected metric names");
    spec->study.objectives.push_back(text->get());
  }
  spec->reference = NumberArray(path, *objectives, "reference_point", "objectives.");
  if (!spec->reference.empty()) {
    const std::string problem =
        optim::CheckReferencePoint(spec->reference, spec->study.objectives.size());
    if (!problem.empty())
      throw UserError(Where(path, *objectives), "objectives.reference_point", problem);
  }
}

void ParseNsga2(const std::string& path, const toml::table& o, optim::Nsga2Options* nsga2) {
  const std::string c = "optimizer.";
  nsga2->population =
      static_cast<int>(GetInteger(path, o, "population", c, false, nsga2->population));
  nsga2->max_evaluations =
      static_cast<int>(GetInteger(path, o, "max_evaluations", c, false, nsga2->max_evaluations));
  nsga2->seed = static_cast<std::uint64_t>(GetInteger(path, o, "seed", c, false, 1));
  nsga2->crossover_probability =
      GetNumber(path, o, "crossover_probability", c, false, nsga2->crossover_probability);
  nsga2->crossover_eta = GetNumber(path, o, "crossover_eta", c, false, nsga2->crossover_eta);
  nsga2->mutation_probability =
      GetNumber(path, o, "mutation_probability", c, false, nsga2->mutation_probability);
  nsga2->mutation_eta = GetNumber(path, o, "mutation_eta", c, false, nsga2->mutation_eta);
  nsga2->constraint_tolerance =
      GetNumber(path, o, "constraint_tolerance", c, false, nsga2->constraint_tolerance);
  if (const toml::node* archive = o.get("archive")) {
    const auto flag = archive->value<bool>();
    if (!flag || !archive->is_boolean())
      throw UserError(Where(path, *archive), "optimizer.archive", "expected true or false");
    nsga2->archive = *flag;
  }
}

void ParseOptimizer(const std::string& path, const toml::table& root, const RunOptions& options,
                    ParetoSpec* spec) {
  if (const auto* o = root["optimizer"].as_table()) {
    CheckKeys(path, *o, "optimizer.",
              {"method", "population", "max_evaluations", "seed", "crossover_probability",
               "crossover_eta", "mutation_probability", "mutation_eta", "archive", "algorithm",
               "levels", "starts", "constraint_tolerance"});
    spec->method = GetChoice(path, *o, "method", "optimizer.", spec->method);
    ParseNsga2(path, *o, &spec->nsga2);
    auto& epsilon = spec->epsilon;
    epsilon.subproblem.algorithm =
        GetString(path, *o, "algorithm", "optimizer.", false, epsilon.subproblem.algorithm);
    epsilon.subproblem.starts =
        static_cast<int>(GetInteger(path, *o, "starts", "optimizer.", false, 1));
    epsilon.subproblem.seed = spec->nsga2.seed;
    epsilon.levels =
        static_cast<int>(GetInteger(path, *o, "levels", "optimizer.", false, epsilon.levels));
    epsilon.max_evaluations = spec->nsga2.max_evaluations;
  }
  spec->nsga2.reference_point = spec->epsilon.reference_point = spec->reference;
  spec->nsga2.threads = spec->epsilon.threads = options.threads;
  spec->study.constraint_tolerance = spec->nsga2.constraint_tolerance;
  std::string error;
  const bool valid = spec->method == optim::ParetoMethod::kNsga2 ? spec->nsga2.IsValid(&error)
                                                                 : spec->epsilon.IsValid(&error);
  if (!valid) throw UserError(SourceLocation{path, 0}, "optimizer", error);
}

// The optimum of the weighted objective, if the study gives one: shown against
// the front.
std::optional<CaseResult> WeightedOptimum(const ParetoSpec& spec, const ResolvedModel& resolved,
                                          const RunOptions& options,
                                          std::vector<double>* objectives) {
  const DesignStudy& design = spec.study;
  if (design.terms.empty()) return std::nullopt;
  optim::OptimizerOptions single;
  single.starts = 4;
  single.seed = spec.nsga2.seed;
  single.max_evaluations = 800;
  single.threads = options.threads;
  const auto problem =
      MakeDesignProblem(design, resolved, {design.terms, design.constraints, {}}, options.threads);
  const auto best = optim::Minimize(*problem, single);
  if (!best.best.ok()) return std::nullopt;
  for (const auto& metric : design.objectives) objectives->push_back(best.best.metrics.Get(metric));
  return DesignCase("weighted", design.space, design.space.FromUnit(best.best_x), best.best,
                    std::string(resolved.model->name()));
}

// The non-dominated designs as cases, by the first objective.
void AddFrontCases(const optim::ParetoFront& front, const DesignStudy& design,
                   const std::string& model_name, StudyResult* result) {
  std::vector<size_t> order(front.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return front.objectives[a] < front.objectives[b]; });
  for (size_t k = 0; k < order.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "front-%03zu", k);
    const size_t i = order[k];
    result->cases.push_back(DesignCase(name, design.space, design.space.FromUnit(front.points[i]),
                                       front.results[i], model_name));
  }
}

// The search of a refinement round: NSGA-II with the round's own seed, the
// previous front as its warm start and [verify] refine_evaluations as its
// budget; the epsilon-constraint method as configured.
RoundSearch RefinementSearch(const ParetoSpec& spec) {
  return [&spec](const optim::Problem& problem, int round,
                 const std::vector<std::vector<double>>& warm_start) {
    if (spec.method == optim::ParetoMethod::kEpsilon)
      return optim::MinimizeEpsilonConstraint(problem, spec.epsilon);
    optim::Nsga2Options options = spec.nsga2;
    options.seed = spec.nsga2.seed + static_cast<std::uint64_t>(round);
    if (spec.verify->refine_evaluations > 0)
      options.max_evaluations = static_cast<int>(spec.verify->refine_evaluations);
    const size_t kept = std::min(warm_start.size(), static_cast<size_t>(options.population));
    options.initial_points.assign(warm_start.begin(), warm_start.begin() + kept);
    return optim::Nsga2(problem, options).Run();
  };
}

// A refinement round's budget must hold one NSGA-II population.
void CheckRefineBudget(const ParetoSpec& spec) {
  if (!spec.verify || !spec.verify->refine || spec.method != optim::ParetoMethod::kNsga2) return;
  const long budget = spec.verify->refine_evaluations;
  if (budget > 0 && budget < spec.nsga2.population) {
    throw UserError(spec.verify->refine_where, "verify.refine_evaluations",
                    "a round needs at least one population (" +
                        std::to_string(spec.nsga2.population) + " evaluations), got " +
                        std::to_string(budget));
  }
}

class ParetoKind final : public TypedStudyKind<ParetoSpec> {
 public:
  std::string_view name() const override { return "pareto"; }
  std::string_view description() const override {
    return "the non-dominated designs of several objectives (NSGA-II, epsilon-constraint)";
  }
  bool is_design_study() const override { return true; }

  std::unique_ptr<StudySpec> Parse(const StudySource& source,
                                   const RunOptions& options) const override {
    const std::string& path = source.path;
    const toml::table root = ParseStudyRoot(source, options);
    CheckKeys(path, root, "",
              {"study", "variables", "objectives", "constraints", "optimizer", "objective",
               "verify", "step_check", "scenarios"});
    auto spec = std::make_unique<ParetoSpec>();
    spec->study = LoadDesignStudy(source, root, options.overrides);
    ParseObjectives(path, root, spec.get());
    spec->study.constraints = ParseConstraints(path, root);
    ParseOptimizer(path, root, options, spec.get());
    if (const auto* weighted = root["objective"].as_table()) {
      spec->study.terms = ParseObjectiveTerms(path, *weighted);
    }
    RequireComputedGoals(spec->study, Resolve(spec->study.model_study, spec->study.set),
                         {spec->study.terms, spec->study.constraints, spec->study.objectives},
                         spec->objectives_where);
    spec->verify = ParseVerify(path, root, spec->study, true, spec->reference);
    CheckRefineBudget(*spec);
    spec->step_check = ParseStepCheck(path, root, spec->study);
    spec->name = GetString(path, *root["study"].as_table(), "name", "study.", false,
                           std::filesystem::path(path).stem().string());
    return spec;
  }

  StudyResult RunSpec(const ParetoSpec& spec, const RunOptions& options) const override {
    const DesignStudy& design = spec.study;
    ResolvedModel resolved = Resolve(design.model_study, design.set);
    const std::string model_name(resolved.model->name());
    const nlohmann::json step_check =
        CheckStudyStep(spec.step_check, design, resolved, options.threads);
    const auto problem =
        MakeDesignProblem(design, resolved, {{}, design.constraints, design.objectives},
                          options.threads, spec.objectives_where);
    StudyRecording recording =
        OpenRecording(spec, options, spec.nsga2.seed, spec.nsga2.max_evaluations);
    recording.monitor->progress_front.reference = spec.reference;  // hypervolume on progress lines
    RecordingProblem recorded(problem->Clone(), &design.space, recording.monitor.get());
    ParetoStudySummary summary;
    if (spec.method == optim::ParetoMethod::kNsga2) {
      // The recording problem carries the study's stop request (ShouldStop).
      summary.run = optim::Nsga2(recorded, spec.nsga2).Run();
    } else {
      summary.run = optim::MinimizeEpsilonConstraint(recorded, spec.epsilon);
    }
    StudyResult result;
    if (spec.verify && spec.verify->refine) {
      summary.run = RefineFront(*spec.verify, design, recorded, std::move(summary.run),
                                RefinementSearch(spec), options, &recording, &result);
    }
    AddFrontCases(summary.run.front, design, model_name, &result);
    std::vector<double> weighted;
    if (auto optimum = WeightedOptimum(spec, resolved, options, &weighted)) {
      result.cases.push_back(std::move(*optimum));
      summary.weighted_objectives = weighted;
    }
    result.goal_met = summary.run.termination != optim::ParetoTermination::kNoFeasiblePoint;
    summary.method = spec.method;
    summary.objectives = design.objectives;
    summary.reference_point = spec.reference;
    summary.replayed_evaluations = recording.monitor->replayed.load();
    summary.termination = StopReason(*recording.monitor, optim::ToString(summary.run.termination));
    result.summary = summary.ToJson();
    if (!step_check.is_null()) (*result.summary)["step_check"] = step_check;
    if (spec.verify && !spec.verify->refine) {
      VerifyDesigns(*spec.verify, design,
                    FrontDesignsToVerify(summary.run.front, design.objectives, *spec.verify),
                    "the front holds no feasible design: nothing to verify", options, &recording,
                    &result);
    }
    recording.Finish(&result);
    if (options.show_progress) PrintProgress(summary.run.BriefReport());
    return result;
  }

  std::unique_ptr<report::KindReport> MakeReport() const override {
    return report::MakeParetoReport();
  }
};

}  // namespace

RAILOPT_REGISTER_STUDY_KIND(ParetoKind);

}  // namespace railopt::runner
