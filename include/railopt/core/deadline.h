// A cooperative time limit for the evaluation running on this thread. A study
// runner arms it around one model evaluation; the models' long loops (time
// steps, frequency points, speed searches) call CheckDeadline(), which throws
// EvaluationTimeout once the limit has passed. The evaluation then unwinds
// like any other, with its memory freed: no thread is abandoned or killed.
//
// Cost: CheckDeadline() is a thread-local counter decrement; the clock is read
// once every kDeadlineCheckStride calls. Unarmed (every evaluation outside a
// timed study), it is one load and one branch.
//
// Thread safety: the deadline is per thread; each evaluation thread arms its own.
#pragma once

#include <chrono>
#include <stdexcept>

namespace railopt::core {

using SteadyTime = std::chrono::steady_clock::time_point;

// Thrown by CheckDeadline: an evaluation outlived the limit its runner set.
// Not a UserError (the input was valid) and not a model failure status (the
// model did not decide it): the runner that armed the limit catches it.
class EvaluationTimeout : public std::runtime_error {
 public:
  EvaluationTimeout() : std::runtime_error("timeout") {}
};

namespace internal {
struct DeadlineState {
  bool armed = false;
  int countdown = 0;
  SteadyTime at{};
};
// constinit: initialized at compile time, so every translation unit reads the
// variable directly; a dynamically initialized extern thread_local is reached
// through a TLS wrapper call instead (slower, and UBSan misreads it as null).
extern constinit thread_local DeadlineState t_deadline;
[[noreturn]] void ThrowEvaluationTimeout();
void CheckDeadlineClock();
}  // namespace internal

// Calls between clock reads: a model's inner step costs 0.1-10 us, so the limit
// is noticed within about a millisecond of passing.
inline constexpr int kDeadlineCheckStride = 64;

// Throws EvaluationTimeout when this thread's armed deadline has passed.
inline void CheckDeadline() {
  // The variable itself, not a reference to it: GCC's UBSan null check on a
  // reference to a thread_local misfires inside some inlined loops.
  if (internal::t_deadline.armed && --internal::t_deadline.countdown <= 0)
    internal::CheckDeadlineClock();
}

// Arms this thread's deadline for its lifetime (restoring the previous one
// after). A time_point::max() deadline arms nothing.
class ScopedDeadline {
 public:
  explicit ScopedDeadline(SteadyTime at);
  ~ScopedDeadline();
  ScopedDeadline(const ScopedDeadline&) = delete;
  ScopedDeadline& operator=(const ScopedDeadline&) = delete;

 private:
  internal::DeadlineState previous_;
};

}  // namespace railopt::core
