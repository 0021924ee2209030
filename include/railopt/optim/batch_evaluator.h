// Evaluates batches of points (multi-start runs, finite-difference stencils,
// sweeps, populations) across OpenMP threads. It honours the problem's declared
// thread safety: shares a kConstant problem, clones a kBasic one per thread, and
// runs a kNone one on a single thread. No locks on the hot path; results are in
// input order, so they are identical for 1 and N threads.
//
// Before each point it asks the problem's ShouldStop(); from the first true on
// it evaluates no further point of the batch and returns
// FitnessResult::NotEvaluated() (not evaluated()) for each point it skipped.
// Points already running finish.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <railopt/model/thread_instances.h>
#include <railopt/optim/problem.h>

namespace railopt::optim {

class BatchEvaluator {
 public:
  // threads <= 0: all cores.
  BatchEvaluator(const Problem& problem, int threads);

  std::vector<FitnessResult> Evaluate(const std::vector<std::vector<double>>& points) const;
  // The same with `stop` asked instead of the problem's ShouldStop() (a
  // problem that evaluates its points as batches of other points is told its
  // caller's stop request).
  std::vector<FitnessResult> Evaluate(const std::vector<std::vector<double>>& points,
                                      const std::function<bool()>& stop) const;
  // True when `results` holds a point skipped on a stop request.
  static bool AnySkipped(const std::vector<FitnessResult>& results);

  int threads() const { return instances_.threads(); }
  // The instance a given thread should use (the shared problem or its clone).
  const Problem& ForThread(int thread) const { return instances_.ForThread(thread); }

 private:
  const Problem& problem_;
  ThreadInstances<Problem> instances_;
};

// Threads to use for `requested` (<= 0: all cores).
int ResolveThreads(int requested);

}  // namespace railopt::optim
