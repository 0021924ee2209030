// One instance per thread of something with a declared thread safety (a model,
// an optimization problem): the shared instance itself for kConstant, a clone
// per thread for kBasic, a single thread for kNone. The batch evaluator and
// the runner's design evaluator share this policy.
#pragma once

#include <memory>
#include <vector>

#include <railopt/model/model.h>

namespace railopt {

// T has `ThreadSafety thread_safety() const` and `std::unique_ptr<T> Clone() const`.
template <class T>
class ThreadInstances {
 public:
  // `threads` >= 1, as resolved by the caller; reduced to 1 for kNone.
  ThreadInstances(const T& shared, int threads) : shared_(shared), threads_(threads) {
    switch (shared.thread_safety()) {
      case ThreadSafety::kNone:
        threads_ = 1;
        break;
      case ThreadSafety::kBasic:
        for (int t = 0; t < threads_; ++t) clones_.push_back(shared.Clone());
        break;
      case ThreadSafety::kConstant:
        break;
    }
  }

  int threads() const { return threads_; }
  // The instance thread `thread` uses (the shared one or its clone).
  const T& ForThread(int thread) const {
    if (clones_.empty()) return shared_;
    return *clones_[static_cast<size_t>(thread) % clones_.size()];
  }

 private:
  const T& shared_;
  int threads_;
  std::vector<std::unique_ptr<T>> clones_;  // kBasic only
};

}  // namespace railopt
