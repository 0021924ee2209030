#include <railopt/optim/batch_evaluator.h>

#include <omp.h>

#include <algorithm>
#include <atomic>

namespace railopt::optim {

int ResolveThreads(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

BatchEvaluator::BatchEvaluator(const Problem& problem, int threads)
    : problem_(problem), instances_(problem, ResolveThreads(threads)) {}

std::vector<FitnessResult> BatchEvaluator::Evaluate(
    const std::vector<std::vector<double>>& points) const {
  return Evaluate(points, nullptr);
}

std::vector<FitnessResult> BatchEvaluator::Evaluate(const std::vector<std::vector<double>>& points,
                                                    const std::function<bool()>& stop) const {
  std::vector<FitnessResult> results(points.size());
  const int n = static_cast<int>(points.size());
  // Inside an enclosing parallel region (e.g. one thread per multi-start run) the
  // batch runs on the calling thread; OpenMP's nested parallelism stays off.
  // It then uses the instance that belongs to the calling (outer) thread.
  const bool nested = omp_in_parallel() != 0;
  const int outer_thread = omp_get_thread_num();
  // A problem that evaluates batches itself (in other processes) gets the
  // whole batch, from the calling thread.
  if (problem_.has_batch_fitness()) {
    if (stop) return problem_.BatchFitness(points, stop);
    return problem_.BatchFitness(points, [this] { return problem_.ShouldStop(); });
  }
  const int threads = nested ? 1 : std::min(instances_.threads(), std::max(n, 1));
  // Once one thread has seen the stop request, every point not yet started is
  // skipped (the request is not asked again).
  std::atomic<bool> stopped{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    const int thread = nested ? outer_thread : omp_get_thread_num();
    const Problem& instance = ForThread(thread);
    FitnessResult& result = results[static_cast<size_t>(i)];
    if (stopped.load(std::memory_order_relaxed) || (stop ? stop() : instance.ShouldStop())) {
      stopped.store(true, std::memory_order_relaxed);
      result = FitnessResult::NotEvaluated();
      continue;
    }
    result = instance.Fitness(points[static_cast<size_t>(i)]);
  }
  return results;
}

bool BatchEvaluator::AnySkipped(const std::vector<FitnessResult>& results) {
  return std::any_of(results.begin(), results.end(),
                     [](const FitnessResult& r) { return !r.evaluated(); });
}

}  // namespace railopt::optim
