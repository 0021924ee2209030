// A Problem decorator for the stop tests: its ShouldStop() turns true once the
// wrapped problem has been evaluated `limit` times, and it counts evaluations
// made after a driver was told to stop (none may be made on one thread) and
// the points it was asked for, in order. Clones share the wrapped problem and
// the counts, so the wrapped problem must be kConstant.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <railopt/optim/problem.h>

namespace railopt::optim::testing {

class StopAfter final : public Problem {
 public:
  StopAfter(const Problem& inner, long limit)
      : inner_(inner), state_(std::make_shared<State>()), limit_(limit) {}

  std::string name() const override { return inner_.name(); }
  size_t dimension() const override { return inner_.dimension(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  size_t objective_count() const override { return inner_.objective_count(); }
  size_t constraint_count() const override { return inner_.constraint_count(); }
  size_t equality_constraint_count() const override { return inner_.equality_constraint_count(); }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    if (state_->stop_seen.load()) ++state_->after_stop;
    ++state_->evaluations;
    {
      const std::lock_guard<std::mutex> lock(state_->mutex);
      state_->points.push_back(x);
    }
    return inner_.Fitness(x);
  }
  ThreadSafety thread_safety() const override { return inner_.thread_safety(); }
  std::unique_ptr<Problem> Clone() const override { return std::make_unique<StopAfter>(*this); }
  bool ShouldStop() const override {
    if (state_->evaluations.load() < limit_) return false;
    state_->stop_seen = true;
    return true;
  }

  long evaluations() const { return state_->evaluations.load(); }
  // Evaluations that started after ShouldStop() had said true.
  long after_stop() const { return state_->after_stop.load(); }
  bool stop_seen() const { return state_->stop_seen.load(); }
  std::vector<std::vector<double>> points() const {
    const std::lock_guard<std::mutex> lock(state_->mutex);
    return state_->points;
  }

 private:
  // Shared by clones, so that a kBasic problem's per-thread copies count together.
  struct State {
    std::atomic<long> evaluations{0};
    std::atomic<long> after_stop{0};
    std::atomic<bool> stop_seen{false};
    std::mutex mutex;
    std::vector<std::vector<double>> points;
  };
  const Problem& inner_;
  std::shared_ptr<State> state_;
  long limit_;
};

}  // namespace railopt::optim::testing
