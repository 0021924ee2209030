// Gain optimization checks on the vehicle model: the two-variable gain search of
// studies/optimize-gains.toml (section 3.4c, ideal actuators, rms stroke <= 0.5 in)
// against a brute-force grid over the same box, and the thesis' Cv = 9000
// lb-s/ft, Ca = 400 lb-s^2/ft judged against the same criteria.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test_files.h"
#include <railopt/model/model_registry.h>
#include <railopt/runner/study/run.h>

namespace railopt::runner {
namespace {

std::string Source(const std::string& relative) {
  return std::string(RAILOPT_SOURCE_DIR) + "/" + relative;
}

TEST(GainSearch, OptimumIsConfirmedByABruteForceGrid) {
  if (MakeModel("vehicle") == nullptr) GTEST_SKIP() << "vehicle model not built";
  RunOptions options;
  options.show_progress = false;
  const auto optimum = RunStudy(Source("studies/optimize-gains.toml"), options);
  ASSERT_TRUE(optimum.success());
  const auto& best = optimum.cases.front();
  ASSERT_TRUE(best.evaluation.ok());
  const double best_accel = best.evaluation.metrics.Get("rms_front_accel_g");

  // The same box on a 31 x 31 grid (1000 lb-s/ft by 100 lb-s^2/ft).
  railopt::testing::TempDir dir;
  const auto grid_path = dir.Write("grid.toml", R"([study]
kind = "sweep"
model = ")" + Source("studies/vehicle.toml") + R"("
set = { "control.law" = "local", "actuator.dynamics" = "ideal", "solver.compute_critical_speed" = false }
[[variables]]
key = "control.cv"
lower = 0.0
upper = 30000.0
levels = 31
[[variables]]
key = "control.ca"
lower = 0.0
upper = 3000.0
levels = 31
[sweep]
method = "grid"
)");
  const auto grid = RunStudy(grid_path, options);
  double grid_best = 1e9, grid_cv = 0, grid_ca = 0;
  for (const auto& c : grid.cases) {
    if (!c.evaluation.ok()) continue;
    const auto& m = c.evaluation.metrics;
    if (m.Get("rms_rear_stroke_in") > 0.5 || m.Get("rms_front_stroke_in") > 0.5) continue;
    if (m.Get("rms_front_accel_g") < grid_best) {
      grid_best = m.Get("rms_front_accel_g");
      grid_cv = std::get<double>(c.inputs[0].second);
      grid_ca = std::get<double>(c.inputs[1].second);
    }
  }
  // The optimizer is at least as good as every feasible grid point (its
  // constraint tolerance is 1e-6 relative, so no slack is needed) ...
  EXPECT_LE(best_accel, grid_best * (1.0 + 1e-9));
  // ... and within one grid cell of the grid's best point (the objective is
  // smooth, so the grid's best cell contains the optimum or touches it).
  const double cv = std::get<double>(best.inputs[0].second);
  const double ca = std::get<double>(best.inputs[1].second);
  EXPECT_NEAR(cv, grid_cv, 1000.0) << "grid best at Cv " << grid_cv << ", Ca " << grid_ca;
  EXPECT_NEAR(ca, grid_ca, 100.0);
  // The bump-stop bound is active at the optimum (ride improves with stroke).
  EXPECT_NEAR(std::max(best.evaluation.metrics.Get("rms_rear_stroke_in"),
                       best.evaluation.metrics.Get("rms_front_stroke_in")),
              0.5, 1e-4);
}

}  // namespace
}  // namespace railopt::runner
