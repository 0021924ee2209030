#include <railopt/optim/optimizer.h>

#include <gtest/gtest.h>

#include <string>

#include "test_problems.h"

namespace railopt::optim {
namespace {

using testing::Hs071;
using testing::Rosenbrock;
using testing::SphereWithFailures;

struct Case {
  std::string algorithm;
  int starts;
  int budget;
  double tolerance;  // on the optimum value (absolute for Rosenbrock, relative for HS071)
};

// Local algorithms converge tightly; global ones are judged on a budget, so their
// tolerance is looser (stated per case).
const std::vector<Case> kRosenbrockCases = {
    {"nlopt:LN_COBYLA", 2, 40000, 1e-4},
    {"nlopt:LN_BOBYQA", 4, 4000, 1e-6},
    {"nlopt:LD_SLSQP", 4, 4000, 1e-6},
    {"nlopt:LD_MMA", 2, 40000, 1e-4},
    {"nlopt:GN_DIRECT_L", 1, 4000, 1e-2},
    {"nlopt:GN_CRS2_LM", 1, 8000, 1e-3},
    {"nlopt:GN_ISRES", 1, 20000, 5e-2},
    {"nlopt:G_MLSL_LDS", 1, 4000, 1e-5},
    {"ipopt", 2, 4000, 1e-6},
};

TEST(Optimizer, RosenbrockEveryAlgorithmFamily) {
  Rosenbrock problem;
  for (const auto& c : kRosenbrockCases) {
    OptimizerOptions options;
    options.algorithm = c.algorithm;
    options.starts = c.starts;
    options.max_evaluations = c.budget;
    options.seed = 7;
    const auto summary = Minimize(problem, options);
    ASSERT_TRUE(summary.found_feasible) << c.algorithm << "\n" << summary.FullReport();
    EXPECT_LT(summary.best.objective, c.tolerance) << c.algorithm << "\n" << summary.FullReport();
    EXPECT_LE(summary.evaluations, c.budget) << c.algorithm;
  }
}

// Constraint-capable algorithms solve HS071 to 1e-4 relative; the others see the
// constraints through a quadratic penalty (weight 1e4), which leaves a small
// violation and so a slightly lower objective: 1 % for them.
const std::vector<Case> kHs071Cases = {
    {"nlopt:LN_COBYLA", 4, 20000, 1e-4},
    {"nlopt:LD_SLSQP", 4, 8000, 1e-4},
    {"nlopt:GN_ISRES", 1, 40000, 1e-2},
    {"nlopt:LN_BOBYQA", 4, 20000, 1e-2},
    {"nlopt:LD_MMA", 4, 20000, 1e-2},
    {"nlopt:GN_DIRECT_L", 1, 20000, 2e-2},
    {"ipopt", 2, 4000, 1e-4},
};

TEST(Optimizer, Hs071EveryAlgorithmFamily) {
  Hs071 problem;
  const double optimum = 17.0140173;
  for (const auto& c : kHs071Cases) {
    OptimizerOptions options;
    options.algorithm = c.algorithm;
    options.starts = c.starts;
    options.max_evaluations = c.budget;
    options.constraint_tolerance = c.tolerance;
    const auto summary = Minimize(problem, options);
    ASSERT_TRUE(summary.best.ok()) << c.algorithm << "\n" << summary.FullReport();
    EXPECT_NEAR(summary.best.objective, optimum, c.tolerance * optimum) << c.algorithm << "\n"
                                                                        << summary.FullReport();
    EXPECT_LE(summary.best.Violation(), c.tolerance) << c.algorithm;
  }
}

TEST(Optimizer, FailedEvaluationsAreInfeasiblePointsNotCrashes) {
  SphereWithFailures problem;
  for (const std::string algorithm :
       {"nlopt:LN_COBYLA", "nlopt:LN_BOBYQA", "nlopt:GN_DIRECT_L", "nlopt:LD_SLSQP", "ipopt"}) {
    OptimizerOptions options;
    options.algorithm = algorithm;
    options.starts = 4;
    options.seed = 3;
    options.max_evaluations = 4000;
    const auto summary = Minimize(problem, options);
    EXPECT_GT(summary.failed_evaluations, 0) << algorithm << ": the test must hit the failures";
    ASSERT_TRUE(summary.found_feasible) << algorithm << "\n" << summary.FullReport();
    EXPECT_NEAR(summary.best_x[0], 0.3, 1e-2) << algorithm;
    EXPECT_NEAR(summary.best_x[1], 0.3, 1e-2) << algorithm;
  }
}

TEST(Optimizer, SameSeedSameResultForOneAndManyThreads) {
  Rosenbrock problem;
  for (const std::string algorithm : {"nlopt:GN_CRS2_LM", "nlopt:LN_COBYLA", "nlopt:LD_SLSQP"}) {
    OptimizerOptions options;
    options.algorithm = algorithm;
    options.starts = 5;
    options.max_evaluations = 3000;
    options.seed = 11;
    options.threads = 1;
    const auto one = Minimize(problem, options);
    options.threads = 2;
    const auto two = Minimize(problem, options);
    EXPECT_EQ(one.evaluations, two.evaluations) << algorithm;
    ASSERT_EQ(one.best_x.size(), two.best_x.size());
    for (size_t i = 0; i < one.best_x.size(); ++i) {
      EXPECT_EQ(one.best_x[i], two.best_x[i]) << algorithm << " x" << i;
    }
    EXPECT_EQ(one.best.objective, two.best.objective) << algorithm;
  }
}

TEST(Optimizer, InvalidOptionsAreUserErrors) {
  Rosenbrock problem;
  OptimizerOptions options;
  options.algorithm = "nlopt:LN_NOPE";
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("unknown NLopt algorithm"), std::string::npos);
  EXPECT_THROW(Minimize(problem, options), UserError);
  options.algorithm = "simplex";
  EXPECT_FALSE(options.IsValid(&error));
  options.algorithm = "ipopt";
  options.starts = 0;
  EXPECT_FALSE(options.IsValid(&error));
}

// The summary's termination names are a contract (the --json "termination");
// a run's names are NLopt's codes in lower case.
TEST(TerminationNamesTest, SummaryAndRunTerminationNames) {
  std::string names;
  for (const TerminationType type :
       {TerminationType::kConverged, TerminationType::kBudgetExhausted,
        TerminationType::kNoFeasiblePoint, TerminationType::kFailure, TerminationType::kStopped})
    names += std::string(names.empty() ? "" : " ") + ToString(type);
  EXPECT_EQ(names, "converged budget-exhausted no-feasible-point failure stopped");
  EXPECT_STREQ(ToString(RunTermination::kFtolReached), "ftol-reached");
  EXPECT_STREQ(ToString(RunTermination::kStopped), "stopped");
  EXPECT_STREQ(ToString(RunTermination::kInitializationFailed), "ipopt-initialization-failed");
  EXPECT_TRUE(Converged(RunTermination::kXtolReached));
  EXPECT_FALSE(Converged(RunTermination::kBudgetExhausted));
  StartSummary start;
  start.termination = RunTermination::kFailure;
  EXPECT_EQ(start.TerminationText(), "failure");
  start.failure = "nlopt failure";
  EXPECT_EQ(start.TerminationText(), "failure: nlopt failure");
}

}  // namespace
}  // namespace railopt::optim
