#include <railopt/runner/cluster/cluster.h>

#include <omp.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>

#include <railopt/core/deadline.h>
#include <railopt/model/model_registry.h>
#include <railopt/optim/batch_evaluator.h>
#include <railopt/runner/base/json_values.h>

namespace railopt::runner {
namespace {

std::atomic<EvaluationCluster*> g_cluster{nullptr};

using Json = nlohmann::json;

ParameterValue ValueOf(const Json& json) {
  if (json.is_boolean()) return json.get<bool>();
  if (json.is_number_integer()) return json.get<std::int64_t>();
  if (json.is_number()) return json.get<double>();
  return json.get<std::string>();
}

Json VariablesJson(const std::vector<optim::Variable>& variables) {
  Json array = Json::array();
  for (const auto& v : variables) {
    array.push_back({v.key, v.lower, v.upper, static_cast<int>(v.scale)});
  }
  return array;
}

Json AssignmentsJson(const std::vector<std::pair<std::string, ParameterValue>>& values) {
  Json array = Json::array();
  for (const auto& [key, value] : values) array.push_back({key, ValueJson(value)});
  return array;
}

std::vector<std::pair<std::string, ParameterValue>> AssignmentsFrom(const Json& json) {
  std::vector<std::pair<std::string, ParameterValue>> values;
  for (const auto& entry : json) values.emplace_back(entry[0], ValueOf(entry[1]));
  return values;
}

optim::ModelProblemDefinition DefinitionFrom(const Json& json) {
  optim::ModelProblemDefinition d;
  d.model_name = json.at("model").get<std::string>();
  d.base = AssignmentsFrom(json.at("base"));
  for (const auto& v : json.at("variables")) {
    optim::Variable variable;
    variable.key = v[0];
    variable.lower = v[1];
    variable.upper = v[2];
    variable.scale = static_cast<optim::Variable::Scale>(v[3].get<int>());
    d.variables.push_back(variable);
  }
  for (const auto& t : json.at("objective")) {
    d.objective.push_back({t[0].get<std::string>(), t[1].get<double>(), t[2].get<double>(), {}});
  }
  for (const auto& c : json.at("constraints")) {
    optim::MetricConstraint constraint;
    constraint.metric = c[0];
    constraint.sense = c[1].get<bool>() ? optim::MetricConstraint::Sense::kMin
                                        : optim::MetricConstraint::Sense::kMax;
    constraint.bound = c[2];
    d.constraints.push_back(constraint);
  }
  d.objective_metrics = json.at("objective_metrics").get<std::vector<std::string>>();
  for (const auto& set : json.at("scenario_sets")) d.scenario_sets.push_back(AssignmentsFrom(set));
  return d;
}

Json ResultJson(const optim::FitnessResult& f, double wall_s, const Metrics::NameList& names) {
  Json entry = {{"status", static_cast<int>(f.status)},
                {"objective", f.objective},
                {"objectives", f.objectives},
                {"constraints", f.constraints},
                {"equalities", f.equalities},
                {"values", f.metrics.values()},
                {"wall_s", wall_s}};
  if (!f.reason.empty()) entry["reason"] = f.reason;
  bool follows = f.metrics.size() <= names.size();
  for (size_t i = 0; follows && i < f.metrics.size(); ++i) follows = f.metrics.name(i) == names[i];
  if (!follows) {
    Json own = Json::array();
    for (size_t i = 0; i < f.metrics.size(); ++i) own.push_back(f.metrics.name(i));
    entry["names"] = own;
  }
  return entry;
}

optim::FitnessResult ResultFrom(const Json& entry,
                                const std::shared_ptr<const Metrics::NameList>& names, int worker) {
  optim::FitnessResult f;
  f.status = static_cast<EvaluationStatus>(entry.at("status").get<int>());
  f.reason = entry.value("reason", "");
  // NaN travels as CBOR's NaN (a float), so the doubles are exact.
  f.objective = entry.at("objective");
  f.objectives = entry.at("objectives").get<std::vector<double>>();
  f.constraints = entry.at("constraints").get<std::vector<double>>();
  f.equalities = entry.at("equalities").get<std::vector<double>>();
  const auto values = entry.at("values").get<std::vector<double>>();
  if (entry.contains("names")) {
    const auto own = entry["names"].get<std::vector<std::string>>();
    for (size_t i = 0; i < values.size(); ++i) f.metrics.AddRecorded(own[i], values[i]);
  } else {
    f.metrics = Metrics(names);
    for (size_t i = 0; i < values.size(); ++i) f.metrics.AddRecorded((*names)[i], values[i]);
  }
  f.wall_time_s = entry.at("wall_s");
  f.worker = worker;
  return f;
}

}  // namespace

EvaluationCluster* ActiveCluster() { return g_cluster.load(); }
void SetActiveCluster(EvaluationCluster* cluster) { g_cluster.store(cluster); }

std::vector<std::uint8_t> DefinitionBytes(const optim::ModelProblemDefinition& d) {
  Json scenario_sets = Json::array();
  for (const auto& set : d.scenario_sets) scenario_sets.push_back(AssignmentsJson(set));
  Json objective = Json::array();
  for (const auto& t : d.objective) objective.push_back({t.metric, t.weight, t.scale});
  Json constraints = Json::array();
  for (const auto& c : d.constraints) {
    constraints.push_back({c.metric, c.sense == optim::MetricConstraint::Sense::kMin, c.bound});
  }
  const Json json = {{"model", d.model_name},
                     {"base", AssignmentsJson(d.base)},
                     {"variables", VariablesJson(d.variables)},
                     {"objective", objective},
                     {"constraints", constraints},
                     {"objective_metrics", d.objective_metrics},
                     {"scenario_sets", scenario_sets}};
  return Json::to_cbor(json);
}

std::vector<std::uint8_t> ResultBytes(const std::vector<optim::FitnessResult>& results,
                                      const std::vector<double>& wall_times_s,
                                      const Metrics::NameList& metric_names) {
  Json array = Json::array();
  for (size_t i = 0; i < results.size(); ++i) {
    array.push_back(ResultJson(results[i], wall_times_s[i], metric_names));
  }
  return Json::to_cbor(array);
}

std::vector<optim::FitnessResult> ResultsFromBytes(
    const std::vector<std::uint8_t>& bytes,
    const std::shared_ptr<const Metrics::NameList>& metric_names, int worker) {
  std::vector<optim::FitnessResult> results;
  for (const auto& entry : Json::from_cbor(bytes)) {
    results.push_back(ResultFrom(entry, metric_names, worker));
  }
  return results;
}

RemoteProblem::RemoteProblem(std::unique_ptr<optim::ModelProblem> local, EvaluationCluster* cluster,
                             double evaluation_timeout_s)
    : local_(std::move(local)),
      cluster_(cluster),
      evaluation_timeout_s_(evaluation_timeout_s),
      definition_(DefinitionBytes(local_->definition())),
      metric_names_(Metrics::MakeNameList(local_->model().metric_names())) {}

optim::FitnessResult RemoteProblem::Fitness(const std::vector<double>& x) const {
  return BatchFitness({x}, [] { return false; }).front();
}

std::vector<optim::FitnessResult> RemoteProblem::BatchFitness(
    const std::vector<std::vector<double>>& points, const std::function<bool()>& stop) const {
  return cluster_->Evaluate(definition_, metric_names_, points, evaluation_timeout_s_, stop);
}

std::unique_ptr<optim::Problem> RemoteProblem::Clone() const {
  return std::make_unique<RemoteProblem>(
      std::unique_ptr<optim::ModelProblem>(
          static_cast<optim::ModelProblem*>(local_->Clone().release())),
      cluster_, evaluation_timeout_s_);
}

WorkerProblem::WorkerProblem(const std::vector<std::uint8_t>& definition) {
  const auto d = DefinitionFrom(Json::from_cbor(definition));
  auto model = MakeModel(d.model_name);
  if (model == nullptr)
    throw UserError("a distributed study's model '" + d.model_name +
                    "' is not registered in this build");
  problem_ = optim::ModelProblem::FromDefinition(std::move(model), d);
  metric_names_ = problem_->model().metric_names();
}

const optim::BatchEvaluator& WorkerProblem::EvaluatorFor(int threads) const {
  if (evaluator_ == nullptr || evaluator_threads_ != threads) {
    evaluator_ = std::make_unique<optim::BatchEvaluator>(*problem_, threads);
    evaluator_threads_ = threads;
  }
  return *evaluator_;
}

std::vector<std::uint8_t> WorkerProblem::EvaluateChunk(
    const std::vector<std::vector<double>>& points, double evaluation_timeout_s,
    int threads) const {
  std::vector<optim::FitnessResult> results(points.size());
  std::vector<double> wall(points.size(), 0.0);
  const optim::BatchEvaluator& evaluator = EvaluatorFor(threads);
  const auto count = static_cast<int>(points.size());
#pragma omp parallel for schedule(dynamic, 1) \
    num_threads(std::min(evaluator.threads(), std::max(count, 1)))
  for (int i = 0; i < count; ++i) {
    const auto index = static_cast<size_t>(i);
    const auto start = std::chrono::steady_clock::now();
    try {
      const core::ScopedDeadline deadline(
          evaluation_timeout_s > 0.0
              ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(evaluation_timeout_s))
              : core::SteadyTime::max());
      results[index] = evaluator.ForThread(omp_get_thread_num()).Fitness(points[index]);
    } catch (const core::EvaluationTimeout&) {
      results[index] = optim::FitnessResult::Failed(EvaluationStatus::kTimeout, "timeout");
    }
    wall[index] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return ResultBytes(results, wall, metric_names_);
}

}  // namespace railopt::runner
