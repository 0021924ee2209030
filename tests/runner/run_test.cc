// The exit code of a finished study (include/railopt/runner/study/run.h), which users' scripts
// read.
#include <railopt/runner/study/run.h>

#include <gtest/gtest.h>

#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {
namespace {

StudyResult Sweep() {
  StudyResult result;
  result.kind = FindStudyKind("sweep");
  return result;
}

TEST(StudyExitCode, ASuccessfulStudyExitsWithZero) {
  EXPECT_EQ(StudyExitCode(Sweep(), false), kExitSuccess);
}

TEST(StudyExitCode, AFailedGoalExitsWithOne) {
  StudyResult result = Sweep();
  result.goal_met = false;
  EXPECT_EQ(StudyExitCode(result, false), kExitFailedCase);
}

// The study's result is complete, but its case database is not: a script that
// reads the database must be told, so this outranks a failed goal.
TEST(StudyExitCode, AStoppedRecorderExitsWithFourEvenWhenTheGoalFailed) {
  StudyResult result = Sweep();
  result.recorder_error = "the case recorder stopped: disk I/O error";
  EXPECT_FALSE(result.record_complete());
  EXPECT_EQ(StudyExitCode(result, false), kExitRecordIncomplete);
  result.goal_met = false;
  EXPECT_EQ(StudyExitCode(result, false), kExitRecordIncomplete);
}

TEST(StudyExitCode, AnInterruptionOutranksEverything) {
  StudyResult result = Sweep();
  result.recorder_error = "stopped";
  result.goal_met = false;
  EXPECT_EQ(StudyExitCode(result, true), kExitInterrupted);
  EXPECT_EQ(static_cast<int>(kExitInterrupted), 130);
}

}  // namespace
}  // namespace railopt::runner
