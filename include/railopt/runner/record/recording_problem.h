// A Problem decorator that records every evaluation in the case recorder, takes
// points already recorded (a resumed study) from the record instead of
// recomputing them, shows progress on stderr, and is the study's stop request:
// its ShouldStop() turns true on a signal or when the wall-time budget is spent,
// and every driver then stops (include/railopt/optim/problem.h). Points a driver skipped are
// never evaluated, so never recorded.
//
// Why replay works for every driver: each driver is deterministic given its seed
// and the fitness values it sees (and independent of the thread count), so
// re-running it against the record asks for exactly the recorded points, in
// order, until the point where the run was killed; from there on it evaluates.
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <railopt/core/deadline.h>
#include <railopt/optim/design_space.h>
#include <railopt/optim/problem.h>
#include <railopt/runner/record/recorder.h>

namespace railopt::runner {

// The non-dominated feasible objective vectors a multi-objective study has
// evaluated so far, for the hypervolume its progress lines show. Producers add
// under a lock (one short push per evaluation); the reporting thread folds
// them into the archive every 2 s.
class ProgressFront {
 public:
  std::vector<double> reference;  // the study's reference point; empty: not tracked
  void Add(const std::vector<double>& objectives);
  // The hypervolume of everything added so far (optim::Hypervolume).
  double Hypervolume();

 private:
  std::mutex mutex_;
  std::vector<std::vector<double>> pending_, archive_;
};

// Shared by all clones of one study's problem.
struct StudyMonitor {
  CaseRecorder* recorder = nullptr;            // nullptr: nothing recorded
  std::map<std::string, RecordedCase> replay;  // by exact point
  std::atomic<long> evaluated{0};              // computed in this process
  std::atomic<long> replayed{0};               // taken from the record
  std::atomic<long> failed{0};
  long expected_total = 0;            // for the ETA (0: unknown)
  double max_wall_time_s = 0.0;       // 0: no budget
  double evaluation_timeout_s = 0.0;  // 0: no per-evaluation limit
  bool show_progress = true;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::atomic<double> best_objective{1e300};  // single-objective studies
  std::atomic<long> last_report_ms{0};
  std::atomic<bool> budget_spent{false};
  ProgressFront progress_front;  // multi-objective studies

  // True once the study must stop (signal or wall-time budget); sets
  // budget_spent when the budget is the reason. Thread-safe.
  bool ShouldStop();
  void MaybeReport();
  // When an evaluation started at `started` must stop: its own time limit or
  // the end of the study's budget, whichever comes first (max(): neither).
  core::SteadyTime EvaluationDeadline(core::SteadyTime started) const;
  // True once the study's wall-time budget has passed.
  bool BudgetPassed() const;
};

// Installs SIGINT/SIGTERM handlers that ask running studies to stop (the
// recorder keeps everything evaluated so far) and ignores SIGXFSZ (a file past
// its size limit is then a failed write, not a killed process).
void InstallStopHandlers();
bool StopRequested();

class RecordingProblem final : public optim::ForwardingProblem {
 public:
  RecordingProblem(std::unique_ptr<optim::Problem> inner, const optim::DesignSpace* space,
                   StudyMonitor* monitor);

  optim::FitnessResult Fitness(const std::vector<double>& x) const override;
  std::unique_ptr<optim::Problem> Clone() const override;
  bool ShouldStop() const override { return monitor_->ShouldStop(); }
  // A distributed study's problem evaluates whole batches on the cluster
  // (has_batch_fitness, forwarded); the points already recorded are replayed
  // here and never sent.
  std::vector<optim::FitnessResult> BatchFitness(const std::vector<std::vector<double>>& points,
                                                 const std::function<bool()>& stop) const override;

 private:
  // The recorded result of x (a resumed study), counted as replayed.
  bool Replayed(const std::vector<double>& x, optim::FitnessResult* f) const;
  // Counts, records and reports one computed evaluation.
  void Store(const std::vector<double>& x, optim::FitnessResult& f, double wall, int thread) const;
  const optim::DesignSpace* space_;
  StudyMonitor* monitor_;
};

// inner.Fitness(x) under the monitor's time limits (its evaluation timeout and
// the study's wall-time budget): a timeout is a failed point "timeout", or,
// once the budget has passed, a point not evaluated. wall_time_s is measured
// here unless the evaluation measured its own (elsewhere, or per scenario).
optim::FitnessResult TimedFitness(const optim::Problem& inner, const std::vector<double>& x,
                                  StudyMonitor* monitor);

// The exact bits of a point, as the replay key.
std::string PointKey(const std::vector<double>& x);
optim::FitnessResult FromRecord(const RecordedCase& record);

}  // namespace railopt::runner
