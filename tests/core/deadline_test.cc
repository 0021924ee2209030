#include <railopt/core/deadline.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace railopt::core {
namespace {

using std::chrono::milliseconds;
using std::chrono::steady_clock;

// A loop as a model's integrator runs it: CheckDeadline once per step.
long StepsUntilTimeout(long max_steps) {
  for (long i = 0; i < max_steps; ++i) {
    CheckDeadline();
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return max_steps;
}

TEST(Deadline, UnarmedNeverThrows) { EXPECT_EQ(StepsUntilTimeout(1000), 1000); }

TEST(Deadline, APassedDeadlineStopsTheLoopSoonAfter) {
  const auto start = steady_clock::now();
  const ScopedDeadline armed(start + milliseconds(20));
  EXPECT_THROW(StepsUntilTimeout(1000000), EvaluationTimeout);
  const auto late = steady_clock::now() - (start + milliseconds(20));
  // Noticed within a stride of 64 steps of 50 us (plus the host's scheduling).
  EXPECT_LT(std::chrono::duration<double>(late).count(), 0.5);
}

TEST(Deadline, ADeadlineAlreadyPastFiresAtTheFirstCheck) {
  const ScopedDeadline armed(steady_clock::now() - milliseconds(1));
  EXPECT_THROW(CheckDeadline(), EvaluationTimeout);
  // Disarmed once fired: the unwinding code may check again without a throw.
  EXPECT_NO_THROW(CheckDeadline());
}

TEST(Deadline, MaxArmsNothingAndScopesRestoreTheOuterDeadline) {
  {
    const ScopedDeadline none(SteadyTime::max());
    EXPECT_EQ(StepsUntilTimeout(200), 200);
  }
  const ScopedDeadline outer(steady_clock::now() - milliseconds(1));
  {
    const ScopedDeadline inner(SteadyTime::max());
    EXPECT_NO_THROW(CheckDeadline());
  }
  EXPECT_THROW(CheckDeadline(), EvaluationTimeout);
}

TEST(Deadline, EachThreadHasItsOwn) {
  const ScopedDeadline armed(steady_clock::now() - milliseconds(1));
  long other = 0;
  std::thread([&] { other = StepsUntilTimeout(200); }).join();
  EXPECT_EQ(other, 200);
  EXPECT_THROW(CheckDeadline(), EvaluationTimeout);
}

}  // namespace
}  // namespace railopt::core
