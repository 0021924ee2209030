// The stop request (Problem::ShouldStop()) reaches every driver: after it
// turns true no further point is evaluated (on one thread: none at all; on
// more, at most the evaluations already running), the skipped points are not
// counted, and the run reports that it was stopped.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "pareto_problems.h"
#include "stop_after.h"
#include "test_problems.h"
#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/design_space.h>
#include <railopt/optim/epsilon_constraint.h>
#include <railopt/optim/optimizer.h>

namespace railopt::optim {
namespace {

using testing::StopAfter;

TEST(Stop, BatchEvaluatorSkipsTheRestOfTheBatch) {
  testing::Rosenbrock rosenbrock;
  const auto points = UniformSamples(50, 2, 7);
  StopAfter problem(rosenbrock, 10);
  const auto results = BatchEvaluator(problem, 1).Evaluate(points);
  ASSERT_EQ(results.size(), 50u);
  for (size_t i = 0; i < results.size(); ++i) {
    EXPECT_EQ(results[i].evaluated(), i < 10) << i;
    EXPECT_EQ(results[i].ok(), i < 10) << i;
  }
  EXPECT_EQ(results[10].reason, "study stopped");
  EXPECT_TRUE(BatchEvaluator::AnySkipped(results));
  EXPECT_EQ(problem.evaluations(), 10);
  EXPECT_EQ(problem.after_stop(), 0);

  StopAfter threaded(rosenbrock, 10);
  const auto two = BatchEvaluator(threaded, 2).Evaluate(points);
  long evaluated = 0;
  for (const auto& r : two) evaluated += r.evaluated() ? 1 : 0;
  EXPECT_EQ(evaluated, threaded.evaluations());
  EXPECT_GE(evaluated, 10);
  EXPECT_LE(threaded.after_stop(), 1) << "only the evaluation in flight on the other thread";
  EXPECT_FALSE(BatchEvaluator::AnySkipped(BatchEvaluator(rosenbrock, 2).Evaluate(points)));
}

OptimizerOptions OneThread(const std::string& algorithm, int starts) {
  OptimizerOptions options;
  options.algorithm = algorithm;
  options.starts = starts;
  options.max_evaluations = 4000;
  options.threads = 1;
  return options;
}

// NLopt without and with finite-difference gradients (the stop then falls in
// the middle of a stencil batch), single and multi-start.
TEST(Stop, NloptRunsStopBeforeTheirNextEvaluation) {
  testing::Rosenbrock rosenbrock;
  for (const std::string algorithm : {"nlopt:LN_COBYLA", "nlopt:LD_SLSQP", "nlopt:GN_CRS2_LM"}) {
    for (const long limit : {1L, 7L, 40L}) {
      for (const int starts : {1, 3}) {
        StopAfter problem(rosenbrock, limit);
        const auto summary = Minimize(problem, OneThread(algorithm, starts));
        const std::string label = algorithm + " limit " + std::to_string(limit);
        EXPECT_EQ(summary.termination, TerminationType::kStopped) << label << summary.FullReport();
        EXPECT_TRUE(summary.stopped) << label;
        EXPECT_EQ(problem.evaluations(), limit) << label;
        EXPECT_EQ(problem.after_stop(), 0) << label;
        EXPECT_EQ(summary.evaluations, limit) << label;
        ASSERT_EQ(summary.starts.size(), static_cast<size_t>(starts));
        for (const auto& run : summary.starts)
          EXPECT_EQ(run.termination, RunTermination::kStopped) << label;
        EXPECT_TRUE(summary.best.ok() && summary.best.evaluated()) << label;
        EXPECT_EQ(summary.best_x.size(), 2u);
      }
    }
  }
}

TEST(Stop, IpoptStopsFromItsIntermediateCallback) {
  testing::Hs071 hs071;
  for (const long limit : {1L, 5L, 30L}) {
    StopAfter problem(hs071, limit);
    const auto summary = Minimize(problem, OneThread("ipopt", 2));
    EXPECT_TRUE(summary.stopped) << limit;
    EXPECT_EQ(problem.evaluations(), limit);
    EXPECT_EQ(problem.after_stop(), 0) << limit;
    EXPECT_EQ(summary.evaluations, limit);
    for (const auto& run : summary.starts)
      EXPECT_EQ(run.termination, RunTermination::kStopped) << limit;
  }
}

TEST(Stop, StoppedBeforeTheFirstEvaluation) {
  testing::Rosenbrock rosenbrock;
  StopAfter problem(rosenbrock, 0);
  const auto summary = Minimize(problem, OneThread("nlopt:LN_COBYLA", 2));
  EXPECT_EQ(problem.evaluations(), 0);
  EXPECT_EQ(summary.evaluations, 0);
  EXPECT_TRUE(summary.stopped);
  EXPECT_EQ(summary.termination, TerminationType::kNoFeasiblePoint);
  EXPECT_NE(summary.message.find("before the first evaluation"), std::string::npos);
  // Each start reports its start point, not evaluated.
  for (const auto& run : summary.starts) {
    EXPECT_EQ(run.best_x, run.initial_x);
    EXPECT_FALSE(run.best.evaluated());
    EXPECT_EQ(run.evaluations, 0);
  }
}

TEST(Stop, EpsilonConstraintEndsItsRunsAndStartsNoOther) {
  testing::TwoSpheres spheres(2);
  EpsilonConstraintOptions options;
  options.subproblem.algorithm = "nlopt:LN_COBYLA";
  options.levels = 6;
  options.max_evaluations = 8 * 100;  // 2 anchors and 6 subproblems of 100
  options.threads = 1;
  const auto complete = MinimizeEpsilonConstraint(spheres, options);
  ASSERT_EQ(complete.termination, ParetoTermination::kCompleted) << complete.message;
  for (const long limit : {0L, 30L, 250L}) {
    StopAfter problem(spheres, limit);
    const auto summary = MinimizeEpsilonConstraint(problem, options);
    EXPECT_EQ(problem.evaluations(), limit);
    EXPECT_EQ(problem.after_stop(), 0) << limit;
    EXPECT_EQ(summary.evaluations, limit);
    EXPECT_LT(summary.generations, complete.generations) << limit;
    if (limit == 0) {
      EXPECT_EQ(summary.termination, ParetoTermination::kNoFeasiblePoint);
      EXPECT_TRUE(summary.front.empty());
    } else {
      EXPECT_EQ(summary.termination, ParetoTermination::kStopped) << summary.message;
      EXPECT_NE(summary.message.find("stopped on request"), std::string::npos) << summary.message;
      EXPECT_FALSE(summary.front.empty());
    }
  }
}

// One outcome field: ok() and evaluated() follow the status; a skipped point
// is recorded as stopped studies have always recorded it.
TEST(FitnessResultTest, TheStatusIsTheOneOutcome) {
  const FitnessResult good;
  EXPECT_TRUE(good.ok());
  EXPECT_TRUE(good.evaluated());
  const FitnessResult failed = FitnessResult::Failed(EvaluationStatus::kUnstable, "unstable");
  EXPECT_FALSE(failed.ok());
  EXPECT_TRUE(failed.evaluated());
  EXPECT_EQ(failed.RecordedStatus(), EvaluationStatus::kUnstable);
  EXPECT_EQ(failed.Violation(), std::numeric_limits<double>::infinity());
  const FitnessResult skipped = FitnessResult::NotEvaluated();
  EXPECT_FALSE(skipped.ok());
  EXPECT_FALSE(skipped.evaluated());
  EXPECT_EQ(skipped.status, EvaluationStatus::kNotEvaluated);
  const Evaluation recorded = skipped.ToEvaluation();
  EXPECT_EQ(recorded.status, EvaluationStatus::kInfeasibleDesign);
  EXPECT_EQ(recorded.reason, "study stopped");
  EXPECT_TRUE(Better(failed, skipped, 1e-9));  // a failure beats a skipped point
  EXPECT_FALSE(Better(skipped, failed, 1e-9));
}

}  // namespace
}  // namespace railopt::optim
