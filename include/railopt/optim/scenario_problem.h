// A design problem over operating scenarios (include/railopt/optim/scenarios.h). Each design
// is evaluated in every scenario, as (design, scenario) pairs of a pair
// problem (ModelProblem::ScenarioPairs, or that problem on a cluster); its
// metrics are the scenarios' (NAME@SCENARIO) and their aggregates (max, min,
// mean), and its goals name those.
//
// Farming out: the pairs of a batch of designs are one batch of the batch
// evaluator, so they spread over the threads like any batch (and over the
// ranks of a distributed run, whose pair problem evaluates batches itself). A
// single design's scenarios run in parallel too: Fitness(x) is a batch of
// one design. A pair costs what a plain evaluation costs; aggregating and
// scoring a design is a pass over its metrics.
//
// Stopping: a design started is finished (Fitness has no stop request); a
// batch's stop request skips the pairs not yet started, and a design with a
// skipped pair is not evaluated (FitnessResult::NotEvaluated).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/goals.h>
#include <railopt/optim/problem.h>
#include <railopt/optim/scenarios.h>

namespace railopt::optim {

class ScenarioProblem final : public Problem {
 public:
  // `pairs`: a problem whose points are a design's coordinates followed by a
  // scenario's index (its dimension: the design's + 1). The goals' metrics are
  // checked against the aggregation's names (UserError naming the metric).
  // threads <= 0: all cores.
  ScenarioProblem(std::unique_ptr<Problem> pairs, ScenarioAggregation aggregation, Goals goals,
                  int threads);

  // The same scenarios, goals and threads over another pair problem (the one
  // a distributed run evaluates on its cluster).
  std::unique_ptr<ScenarioProblem> WithPairs(std::unique_ptr<Problem> pairs) const;
  const Problem& pairs() const { return *pairs_; }
  const ScenarioAggregation& aggregation() const { return aggregation_; }

  std::string name() const override { return pairs_->name(); }
  size_t dimension() const override { return pairs_->dimension() - 1; }
  std::vector<double> lower_bounds() const override;
  std::vector<double> upper_bounds() const override;
  size_t objective_count() const override {
    return goals_.objective_metrics.empty() ? 1 : goals_.objective_metrics.size();
  }
  size_t constraint_count() const override { return goals_.constraints.size(); }
  FitnessResult Fitness(const std::vector<double>& x) const override;
  // Clones share nothing: each has its pair problem and its own threads.
  ThreadSafety thread_safety() const override { return pairs_->thread_safety(); }
  std::unique_ptr<Problem> Clone() const override;
  bool has_batch_fitness() const override { return true; }
  std::vector<FitnessResult> BatchFitness(const std::vector<std::vector<double>>& points,
                                          const std::function<bool()>& stop) const override;

 private:
  std::unique_ptr<Problem> pairs_;
  ScenarioAggregation aggregation_;
  Goals goals_;
  int threads_;
  std::unique_ptr<BatchEvaluator> evaluator_;  // over *pairs_
};

}  // namespace railopt::optim
