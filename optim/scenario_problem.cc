#include <railopt/optim/scenario_problem.h>

#include <span>

namespace railopt::optim {

ScenarioProblem::ScenarioProblem(std::unique_ptr<Problem> pairs, ScenarioAggregation aggregation,
                                 Goals goals, int threads)
    : pairs_(std::move(pairs)),
      aggregation_(std::move(aggregation)),
      goals_(std::move(goals)),
      threads_(threads) {
  RAILOPT_CHECK(pairs_ != nullptr && pairs_->dimension() >= 2,
                "a pair problem has a design and a scenario coordinate");
  goals_.Check([this](const std::string& metric, const SourceLocation& where) {
    aggregation_.RequireMetric(metric, where);
  });
  evaluator_ = std::make_unique<BatchEvaluator>(*pairs_, threads_);
}

std::unique_ptr<ScenarioProblem> ScenarioProblem::WithPairs(std::unique_ptr<Problem> pairs) const {
  return std::make_unique<ScenarioProblem>(std::move(pairs), aggregation_, goals_, threads_);
}

std::vector<double> ScenarioProblem::lower_bounds() const {
  auto bounds = pairs_->lower_bounds();
  bounds.pop_back();
  return bounds;
}

std::vector<double> ScenarioProblem::upper_bounds() const {
  auto bounds = pairs_->upper_bounds();
  bounds.pop_back();
  return bounds;
}

FitnessResult ScenarioProblem::Fitness(const std::vector<double>& x) const {
  return BatchFitness({x}, [] { return false; }).front();
}

std::unique_ptr<Problem> ScenarioProblem::Clone() const { return WithPairs(pairs_->Clone()); }

std::vector<FitnessResult> ScenarioProblem::BatchFitness(
    const std::vector<std::vector<double>>& points, const std::function<bool()>& stop) const {
  const size_t scenarios = aggregation_.scenario_count();
  // Design-major: the pairs of design d are d*S .. d*S + S - 1.
  std::vector<std::vector<double>> pair_points;
  pair_points.reserve(points.size() * scenarios);
  for (const auto& x : points) {
    for (size_t s = 0; s < scenarios; ++s) {
      pair_points.push_back(x);
      pair_points.back().push_back(static_cast<double>(s));
    }
  }
  const std::vector<FitnessResult> pairs = evaluator_->Evaluate(pair_points, stop);
  std::vector<FitnessResult> results;
  results.reserve(points.size());
  for (size_t d = 0; d < points.size(); ++d) {
    FitnessResult design = aggregation_.Aggregate(
        std::span<const FitnessResult>(pairs).subspan(d * scenarios, scenarios));
    const std::string absent = design.ok() ? goals_.FirstAbsentMetric(design.metrics) : "";
    if (!absent.empty()) design = Goals::AbsentGoal(absent);
    if (design.ok()) goals_.Score(design.metrics, &design);
    results.push_back(std::move(design));
  }
  return results;
}

}  // namespace railopt::optim
