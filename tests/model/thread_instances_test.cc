// ThreadInstances: the shared instance for kConstant, one clone per thread for
// kBasic, one thread for kNone.
#include <gtest/gtest.h>

#include <memory>

#include <railopt/model/thread_instances.h>

namespace railopt {
namespace {

struct Thing {
  ThreadSafety safety;
  ThreadSafety thread_safety() const { return safety; }
  std::unique_ptr<Thing> Clone() const { return std::make_unique<Thing>(*this); }
};

TEST(ThreadInstances, ConstantSharesTheInstance) {
  const Thing shared{ThreadSafety::kConstant};
  const ThreadInstances<Thing> instances(shared, 3);
  EXPECT_EQ(instances.threads(), 3);
  EXPECT_EQ(&instances.ForThread(0), &shared);
  EXPECT_EQ(&instances.ForThread(2), &shared);
}

TEST(ThreadInstances, BasicGivesEachThreadItsOwnClone) {
  const Thing shared{ThreadSafety::kBasic};
  const ThreadInstances<Thing> instances(shared, 2);
  EXPECT_EQ(instances.threads(), 2);
  EXPECT_NE(&instances.ForThread(0), &shared);
  EXPECT_NE(&instances.ForThread(0), &instances.ForThread(1));
  EXPECT_EQ(&instances.ForThread(2), &instances.ForThread(0));  // wraps, never out of range
}

TEST(ThreadInstances, NoneRunsOnOneThread) {
  const Thing shared{ThreadSafety::kNone};
  const ThreadInstances<Thing> instances(shared, 4);
  EXPECT_EQ(instances.threads(), 1);
  EXPECT_EQ(&instances.ForThread(0), &shared);
}

}  // namespace
}  // namespace railopt
