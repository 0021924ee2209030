#include <railopt/optim/design_space.h>

#include <gtest/gtest.h>

#include <cmath>

namespace railopt::optim {
namespace {

TEST(DesignSpace, LinearAndLogScalesRoundTrip) {
  Variable linear{"a", 0.0, 30000.0, Variable::Scale::kLinear, {}};
  Variable log{"b", 0.1, 1000.0, Variable::Scale::kLog, {}};
  EXPECT_DOUBLE_EQ(linear.FromUnit(0.5), 15000.0);
  EXPECT_NEAR(log.FromUnit(0.5), 10.0, 1e-12);  // geometric midpoint
  EXPECT_NEAR(log.ToUnit(log.FromUnit(0.37)), 0.37, 1e-12);
}

TEST(DesignSpace, LatinHypercubeHasOnePointPerStratum) {
  const size_t n = 50;
  const auto points = LatinHypercube(n, 3, 5);
  for (size_t d = 0; d < 3; ++d) {
    std::vector<int> count(n, 0);
    for (const auto& p : points) count[static_cast<size_t>(p[d] * static_cast<double>(n))]++;
    for (int c : count) EXPECT_EQ(c, 1);
  }
  EXPECT_EQ(LatinHypercube(n, 3, 5), points) << "seeded: same points every time";
  EXPECT_NE(LatinHypercube(n, 3, 6), points);
}

TEST(DesignSpace, GridCoversTheCorners) {
  const auto points = Grid({3, 2});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points.front(), (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(points.back(), (std::vector<double>{1.0, 1.0}));
}

}  // namespace
}  // namespace railopt::optim
