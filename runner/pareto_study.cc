#include "runner/pareto_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "optim/epsilon_constraint.h"
#include "optim/nsga2.h"
#include "optim/optimizer.h"
#include "runner/design_study.h"
#include "runner/toml_util.h"

namespace railopt::runner {
namespace {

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

}  // namespace

StudyResult RunPareto(const std::string& path, const RunOptions& options) {
  const toml::table root = ParseTomlFile(path);
  CheckKeys(path, root, "",
            {"study", "variables", "objectives", "constraints", "optimizer", "objective"});
  const DesignStudy design = LoadDesignStudy(path, options.overrides, {"max_wall_time_s"});

  const auto* objectives = root["objectives"].as_table();
  if (objectives == nullptr)
    throw UserError(SourceLocation{path, 0}, "objectives", "missing [objectives]");
  CheckKeys(path, *objectives, "objectives.", {"metrics", "reference_point"});
  std::vector<std::string> metrics;
  if (const auto* list = (*objectives)["metrics"].as_array()) {
    for (const auto& entry : *list) {
      const auto* text = entry.as_string();
      if (text == nullptr)
        throw UserError(Where(path, entry), "objectives.metrics", "expected metric names");
      metrics.push_back(text->get());
    }
  } else {
    throw UserError(Where(path, *objectives), "objectives.metrics",
                    "expected an array of metric names");
  }
  const std::vector<double> reference =
      NumberArray(path, *objectives, "reference_point", "objectives.");
  if (!reference.empty()) {
    const std::string problem = optim::CheckReferencePoint(reference, metrics.size());
    if (!problem.empty())
      throw UserError(Where(path, *objectives), "objectives.reference_point", problem);
  }
  const auto constraints = ParseConstraints(path, root);

  std::string method = "nsga2";
  optim::Nsga2Options nsga2;
  optim::EpsilonConstraintOptions epsilon;
  if (const auto* o = root["optimizer"].as_table()) {
    CheckKeys(path, *o, "optimizer.",
              {"method", "population", "max_evaluations", "seed", "crossover_probability",
               "crossover_eta", "mutation_probability", "mutation_eta", "archive", "algorithm",
               "levels", "starts", "constraint_tolerance"});
    method = GetString(path, *o, "method", "optimizer.", false, method);
    nsga2.population =
        static_cast<int>(GetInteger(path, *o, "population", "optimizer.", false, nsga2.population));
    nsga2.max_evaluations = static_cast<int>(
        GetInteger(path, *o, "max_evaluations", "optimizer.", false, nsga2.max_evaluations));
    nsga2.seed = static_cast<std::uint64_t>(GetInteger(path, *o, "seed", "optimizer.", false, 1));
    nsga2.crossover_probability = GetNumber(path, *o, "crossover_probability", "optimizer.", false,
                                            nsga2.crossover_probability);
    nsga2.crossover_eta =
        GetNumber(path, *o, "crossover_eta", "optimizer.", false, nsga2.crossover_eta);
    nsga2.mutation_probability = GetNumber(path, *o, "mutation_probability", "optimizer.", false,
                                           nsga2.mutation_probability);
    nsga2.mutation_eta =
        GetNumber(path, *o, "mutation_eta", "optimizer.", false, nsga2.mutation_eta);
    nsga2.constraint_tolerance = GetNumber(path, *o, "constraint_tolerance", "optimizer.", false,
                                           nsga2.constraint_tolerance);
    if (const toml::node* archive = o->get("archive")) {
      const auto flag = archive->value<bool>();
      if (!flag || !archive->is_boolean())
        throw UserError(Where(path, *archive), "optimizer.archive", "expected true or false");
      nsga2.archive = *flag;
    }
    epsilon.subproblem.algorithm =
        GetString(path, *o, "algorithm", "optimizer.", false, epsilon.subproblem.algorithm);
    epsilon.subproblem.starts =
        static_cast<int>(GetInteger(path, *o, "starts", "optimizer.", false, 1));
    epsilon.subproblem.seed = nsga2.seed;
    epsilon.levels =
        static_cast<int>(GetInteger(path, *o, "levels", "optimizer.", false, epsilon.levels));
    epsilon.max_evaluations = nsga2.max_evaluations;
  }
  nsga2.reference_point = reference;
  nsga2.threads = options.threads;
  epsilon.reference_point = reference;
  epsilon.threads = options.threads;
  std::string error;
  if (method == "nsga2") {
    if (!nsga2.IsValid(&error)) throw UserError(SourceLocation{path, 0}, "optimizer", error);
  } else if (method == "epsilon") {
    if (!epsilon.IsValid(&error)) throw UserError(SourceLocation{path, 0}, "optimizer", error);
  } else {
    throw UserError(SourceLocation{path, 0}, "optimizer.method",
                    "expected \"nsga2\" or \"epsilon\", got \"" + method + "\"");
  }

  ResolvedModel resolved = Resolve(design.model_study, design.set);
  const std::string model_name(resolved.model->name());
  const ParameterSet base = resolved.parameters;
  const auto problem = optim::ModelProblem::MultiObjective(
      resolved.model->Clone(), base, design.space, metrics, constraints, Where(path, *objectives));

  // The weighted objective of the optimizer issue, if given: its optimum is
  // shown against the front.
  std::vector<optim::ObjectiveTerm> weighted_terms;
  if (const auto* weighted = root["objective"].as_table()) {
    weighted_terms = ParseObjectiveTerms(path, *weighted);
  }

  const double study_budget_s =
      GetNumber(path, *root["study"].as_table(), "max_wall_time_s", "study.", false, 0.0);
  StudyRecording recording =
      OpenRecording(path, "pareto", options, nsga2.seed, nsga2.max_evaluations, study_budget_s);
  RecordingProblem recorded(problem->Clone(), &design.space, recording.monitor.get());
  optim::ParetoSummary summary;
  if (method == "nsga2") {
    optim::Nsga2 driver(recorded, nsga2);
    StudyMonitor* monitor = recording.monitor.get();
    driver.set_stop_request([monitor] { return monitor->ShouldStop(); });
    summary = driver.Run();
  } else {
    summary = optim::MinimizeEpsilonConstraint(recorded, epsilon);
  }

  StudyResult result;
  result.path = path;
  result.kind = "pareto";
  result.name = GetString(path, *root["study"].as_table(), "name", "study.", false,
                          std::filesystem::path(path).stem().string());
  // The non-dominated designs, by the first objective.
  std::vector<size_t> order(summary.front.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return summary.front.objectives[a] < summary.front.objectives[b];
  });
  for (size_t k = 0; k < order.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "front-%03zu", k);
    const size_t i = order[k];
    result.cases.push_back(DesignCase(name, design.space,
                                      design.space.FromUnit(summary.front.points[i]),
                                      summary.front.results[i], model_name));
  }
  nlohmann::json weighted_json = nullptr;
  if (!weighted_terms.empty()) {
    optim::OptimizerOptions single;
    single.starts = 4;
    single.seed = nsga2.seed;
    single.max_evaluations = 800;
    single.threads = options.threads;
    optim::ModelProblem weighted_problem(resolved.model->Clone(), base, design.space,
                                         weighted_terms, constraints);
    const auto best = optim::Minimize(weighted_problem, single);
    if (best.best.ok) {
      CaseResult c = DesignCase("weighted", design.space, design.space.FromUnit(best.best_x),
                                best.best, model_name);
      weighted_json = nlohmann::json::array();
      for (const auto& metric : metrics) weighted_json.push_back(best.best.metrics.Get(metric));
      result.cases.push_back(std::move(c));
    }
  }
  result.goal_met = summary.termination != optim::ParetoTermination::kNoFeasiblePoint;
  result.summary = {
      {"evaluations", summary.evaluations},
      {"failed_evaluations", summary.failed_evaluations},
      {"repeated_evaluations", summary.repeated_evaluations},
      {"replayed_evaluations", recording.monitor->replayed.load()},
      {"method", method},
      {"algorithm", summary.algorithm},
      {"termination", optim::ToString(summary.termination)},
      {"message", summary.message},
      {"objectives", metrics},
      {"reference_point", reference},
      {"hypervolume", std::isfinite(summary.hypervolume) ? nlohmann::json(summary.hypervolume)
                                                         : nlohmann::json(nullptr)},
      {"front_size", summary.front.size()},
      {"generations", summary.generations},
      {"optimizer_wall_time_s", summary.wall_time_s}};
  if (!weighted_json.is_null()) result.summary["weighted_objectives"] = weighted_json;
  if (recording.monitor->budget_spent) result.summary["termination"] = "wall-time-budget";
  if (StopRequested()) result.summary["termination"] = "interrupted";
  recording.Finish(&result);
  if (options.show_progress) std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());
  return result;
}

}  // namespace railopt::runner
