// Design studies across processes. A study's algorithm and its recorder stay
// in this process (rank 0); the evaluations of its model problem go to an
// EvaluationCluster, whose workers rebuild the same problem from its
// definition and evaluate batches of points. The transport (MPI) is a plugin
// (mpi/, loaded by include/railopt/runner/cluster/distributed.h); this file is what the runner and
// the plugin share: the interface, the problem that forwards to it, and the wire format of
// problems, points and results (docs/distributed.md).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/model_problem.h>
#include <railopt/optim/problem.h>

namespace railopt::runner {

class EvaluationCluster {
 public:
  virtual ~EvaluationCluster() = default;
  // Evaluates `points` of the problem `definition` (ModelProblemDefinition as
  // DefinitionBytes) on the workers, in input order. Points not sent when
  // `stop` turns true are NotEvaluated. Thread-safe: several threads of rank 0
  // (multi-start runs) may submit at once.
  virtual std::vector<optim::FitnessResult> Evaluate(
      const std::vector<std::uint8_t>& definition,
      const std::shared_ptr<const Metrics::NameList>& metric_names,
      const std::vector<std::vector<double>>& points, double evaluation_timeout_s,
      const std::function<bool()>& stop) = 0;
  virtual int workers() const = 0;
};

// The process's cluster while a distributed run is active (nullptr otherwise):
// every design study's model problem then evaluates on it.
EvaluationCluster* ActiveCluster();
void SetActiveCluster(EvaluationCluster* cluster);

// A model problem whose evaluations run on the active cluster. Bounds, counts
// and exact gradients are the wrapped problem's, computed here.
class RemoteProblem final : public optim::Problem {
 public:
  RemoteProblem(std::unique_ptr<optim::ModelProblem> local, EvaluationCluster* cluster,
                double evaluation_timeout_s);

  std::string name() const override { return local_->name(); }
  size_t dimension() const override { return local_->dimension(); }
  std::vector<double> lower_bounds() const override { return local_->lower_bounds(); }
  std::vector<double> upper_bounds() const override { return local_->upper_bounds(); }
  size_t objective_count() const override { return local_->objective_count(); }
  size_t constraint_count() const override { return local_->constraint_count(); }
  size_t equality_constraint_count() const override { return local_->equality_constraint_count(); }
  optim::FitnessResult Fitness(const std::vector<double>& x) const override;
  bool has_gradient() const override { return local_->has_gradient(); }
  bool Gradient(const std::vector<double>& x, std::vector<double>* objective_gradient,
                std::vector<std::vector<double>>* constraint_jacobian) const override {
    return local_->Gradient(x, objective_gradient, constraint_jacobian);
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<optim::Problem> Clone() const override;
  bool has_batch_fitness() const override { return true; }
  std::vector<optim::FitnessResult> BatchFitness(const std::vector<std::vector<double>>& points,
                                                 const std::function<bool()>& stop) const override;

 private:
  std::unique_ptr<optim::ModelProblem> local_;
  EvaluationCluster* cluster_;
  double evaluation_timeout_s_;
  std::vector<std::uint8_t> definition_;
  std::shared_ptr<const Metrics::NameList> metric_names_;
};

// The wire format (CBOR: doubles travel bit-exact).
std::vector<std::uint8_t> DefinitionBytes(const optim::ModelProblemDefinition& definition);
// `metric_names`: as below, the list a result's metrics usually follow.
std::vector<std::uint8_t> ResultBytes(const std::vector<optim::FitnessResult>& results,
                                      const std::vector<double>& wall_times_s,
                                      const Metrics::NameList& metric_names);
// `metric_names`: the model's metric_names() (Metrics::MakeNameList); a
// result whose metrics follow it travels as values only.
std::vector<optim::FitnessResult> ResultsFromBytes(
    const std::vector<std::uint8_t>& bytes,
    const std::shared_ptr<const Metrics::NameList>& metric_names, int worker);

// A worker's side: the problem a definition describes (MakeModel of its
// model's name), and the evaluation of a chunk of points on it across this
// process's threads, each under the study's per-evaluation time limit.
class WorkerProblem {
 public:
  explicit WorkerProblem(const std::vector<std::uint8_t>& definition);
  // Not thread safe: one serving loop per worker calls it. The per-thread
  // clones of the problem are made once, at the first chunk, and kept.
  std::vector<std::uint8_t> EvaluateChunk(const std::vector<std::vector<double>>& points,
                                          double evaluation_timeout_s, int threads) const;

 private:
  const optim::BatchEvaluator& EvaluatorFor(int threads) const;

  std::unique_ptr<optim::ModelProblem> problem_;
  Metrics::NameList metric_names_;
  mutable std::unique_ptr<optim::BatchEvaluator> evaluator_;
  mutable int evaluator_threads_ = 0;
};

}  // namespace railopt::runner
