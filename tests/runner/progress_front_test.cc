// The hypervolume a multi-objective study's progress lines show.
#include <gtest/gtest.h>

#include <vector>

#include <railopt/optim/pareto.h>
#include <railopt/runner/record/recording_problem.h>

namespace railopt::runner {
namespace {

TEST(ProgressFront, IsTheHypervolumeOfEverythingFeasibleAddedSoFar) {
  ProgressFront front;
  front.reference = {1.0, 1.0};
  EXPECT_EQ(front.Hypervolume(), 0.0);
  const std::vector<std::vector<double>> points = {
      {0.5, 0.5}, {0.2, 0.8}, {0.6, 0.6} /* dominated */, {0.5, 0.5} /* again */, {0.8, 0.1}};
  for (const auto& p : points) front.Add(p);
  EXPECT_DOUBLE_EQ(front.Hypervolume(), optim::Hypervolume(points, front.reference));
  // A later point that dominates part of the archive replaces it.
  front.Add({0.1, 0.1});
  EXPECT_DOUBLE_EQ(front.Hypervolume(), 0.81);
}

}  // namespace
}  // namespace railopt::runner
