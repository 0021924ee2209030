#include <railopt/core/deadline.h>

namespace railopt::core {
namespace internal {

constinit thread_local DeadlineState t_deadline;

void ThrowEvaluationTimeout() { throw EvaluationTimeout(); }

void CheckDeadlineClock() {
  t_deadline.countdown = kDeadlineCheckStride;
  if (std::chrono::steady_clock::now() >= t_deadline.at) {
    // Disarmed first: the unwinding code (destructors, a catch that logs) may
    // call CheckDeadline again and must not throw a second time.
    t_deadline.armed = false;
    ThrowEvaluationTimeout();
  }
}

}  // namespace internal

ScopedDeadline::ScopedDeadline(SteadyTime at) : previous_(internal::t_deadline) {
  internal::DeadlineState& d = internal::t_deadline;
  d.armed = at != SteadyTime::max();
  d.countdown = 1;  // the first check reads the clock: a deadline already past fires at once
  d.at = at;
}

ScopedDeadline::~ScopedDeadline() { internal::t_deadline = previous_; }

}  // namespace railopt::core
