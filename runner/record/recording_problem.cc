#include <railopt/runner/record/recording_problem.h>

#include <omp.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>

#include <railopt/optim/pareto.h>
#include <railopt/optim/scenario_problem.h>
#include <railopt/runner/cluster/cluster.h>

namespace railopt::runner {
namespace {

volatile std::sig_atomic_t g_stop_requested = 0;

extern "C" void HandleStopSignal(int) { g_stop_requested = 1; }

double ElapsedS(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Lowers the monitor's best feasible objective (single-objective studies), or
// adds a feasible point to the progress front (multi-objective ones).
void UpdateBest(StudyMonitor* monitor, const optim::FitnessResult& f, size_t objectives) {
  if (!f.Feasible(1e-6)) return;
  if (objectives > 1 && !monitor->progress_front.reference.empty()) {
    monitor->progress_front.Add(f.objectives);
    return;
  }
  if (objectives != 1) return;
  double best = monitor->best_objective.load();
  while (f.objective < best && !monitor->best_objective.compare_exchange_weak(best, f.objective)) {
  }
}

}  // namespace

void InstallStopHandlers() {
  std::signal(SIGINT, HandleStopSignal);
  std::signal(SIGTERM, HandleStopSignal);
  // A file grown past the size limit (RLIMIT_FSIZE, a quota) would kill the
  // process with SIGXFSZ and lose the result; ignored, the write fails (EFBIG)
  // and the recorder reports it as it reports a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
}

bool StopRequested() { return g_stop_requested != 0; }

bool StudyMonitor::ShouldStop() {
  if (StopRequested()) return true;
  if (BudgetPassed()) {
    budget_spent = true;
    return true;
  }
  return false;
}

bool StudyMonitor::BudgetPassed() const {
  return max_wall_time_s > 0.0 && ElapsedS(start) > max_wall_time_s;
}

core::SteadyTime StudyMonitor::EvaluationDeadline(core::SteadyTime started) const {
  using std::chrono::duration;
  using std::chrono::duration_cast;
  core::SteadyTime at = core::SteadyTime::max();
  if (evaluation_timeout_s > 0.0)
    at = started + duration_cast<std::chrono::nanoseconds>(duration<double>(evaluation_timeout_s));
  if (max_wall_time_s > 0.0) {
    at = std::min(
        at, start + duration_cast<std::chrono::nanoseconds>(duration<double>(max_wall_time_s)));
  }
  return at;
}

void StudyMonitor::MaybeReport() {
  if (!show_progress) return;
  const double elapsed = ElapsedS(start);
  const long now_ms = static_cast<long>(elapsed * 1000.0);
  long last = last_report_ms.load();
  if (now_ms - last < 2000 || !last_report_ms.compare_exchange_strong(last, now_ms)) return;
  const long done = evaluated.load() + replayed.load();
  const double rate = static_cast<double>(evaluated.load()) / std::max(elapsed, 1e-9);
  std::string eta = "?";
  if (expected_total > 0 && rate > 0.0) {
    const double remaining = std::max(0.0, static_cast<double>(expected_total - done)) / rate;
    char text[32];
    std::snprintf(text, sizeof text, "%.0f s", remaining);
    eta = text;
  }
  char best[64] = "best n/a";
  if (!progress_front.reference.empty()) {
    std::snprintf(best, sizeof best, "hypervolume %.6g", progress_front.Hypervolume());
  } else if (best_objective.load() < 1e299) {
    std::snprintf(best, sizeof best, "best %.6g", best_objective.load());
  }
  std::fprintf(stderr,
               "[railopt] %ld/%ld evaluations (%ld replayed, %ld failed), %.0f/s, %s, ETA %s\n",
               done, expected_total, replayed.load(), failed.load(), rate, best, eta.c_str());
}

void ProgressFront::Add(const std::vector<double>& objectives) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(objectives);
}

double ProgressFront::Hypervolume() {
  std::lock_guard<std::mutex> lock(mutex_);
  // Keep the non-dominated points only: the archive stays the size of a front,
  // and folding a point in costs one pass over it.
  auto dominates = [](const std::vector<double>& a, const std::vector<double>& b) {
    bool better = false;
    for (size_t k = 0; k < a.size(); ++k) {
      if (a[k] > b[k]) return false;
      better = better || a[k] < b[k];
    }
    return better;
  };
  for (const auto& point : pending_) {
    const bool dominated = std::any_of(archive_.begin(), archive_.end(), [&](const auto& kept) {
      return dominates(kept, point) || kept == point;
    });
    if (dominated) continue;
    std::erase_if(archive_, [&](const auto& kept) { return dominates(point, kept); });
    archive_.push_back(point);
  }
  pending_.clear();
  return archive_.empty() ? 0.0 : optim::Hypervolume(archive_, reference);
}

std::string PointKey(const std::vector<double>& x) {
  std::string key(x.size() * sizeof(double), '\0');
  if (!x.empty()) std::memcpy(key.data(), x.data(), key.size());
  return key;
}

optim::FitnessResult FromRecord(const RecordedCase& record) {
  optim::FitnessResult f;
  f.status = record.status;
  f.reason = record.reason;
  f.objective = record.objective;
  f.objectives = record.objectives;
  f.constraints = record.constraints;
  f.equalities = record.equalities;
  f.metrics = record.metrics;
  return f;
}

optim::FitnessResult TimedFitness(const optim::Problem& inner, const std::vector<double>& x,
                                  StudyMonitor* monitor) {
  const auto start = std::chrono::steady_clock::now();
  optim::FitnessResult f;
  try {
    const core::ScopedDeadline deadline(monitor->EvaluationDeadline(start));
    f = inner.Fitness(x);
  } catch (const core::EvaluationTimeout&) {
    // The study's budget ran out mid-evaluation: the point is not a result
    // (it is not recorded, and resume computes it). Its own limit: a failed
    // case, recorded like any other, and the study goes on.
    if (monitor->BudgetPassed()) {
      monitor->budget_spent = true;
      return optim::FitnessResult::NotEvaluated();
    }
    f = optim::FitnessResult::Failed(EvaluationStatus::kTimeout, "timeout");
  }
  if (f.wall_time_s < 0.0) f.wall_time_s = ElapsedS(start);
  return f;
}

namespace {

// The (design, scenario) pairs of a study over scenarios, evaluated in this
// process: each pair under the study's time limits on whichever thread runs
// it, as a plain design is.
class TimedPairs final : public optim::ForwardingProblem {
 public:
  TimedPairs(std::unique_ptr<optim::Problem> inner, StudyMonitor* monitor)
      : ForwardingProblem(std::move(inner)), monitor_(monitor) {}
  optim::FitnessResult Fitness(const std::vector<double>& x) const override {
    return TimedFitness(inner(), x, monitor_);
  }
  // Each pair is timed on its own: no batch path around Fitness.
  bool has_batch_fitness() const override { return false; }
  std::unique_ptr<optim::Problem> Clone() const override {
    return std::make_unique<TimedPairs>(inner().Clone(), monitor_);
  }

 private:
  StudyMonitor* monitor_;
};

// A model problem's evaluations in this run: on the cluster in a distributed
// run; a scenario pair's under the study's time limits here otherwise. A
// problem already placed (a clone of one) stays as it is.
std::unique_ptr<optim::Problem> Placed(std::unique_ptr<optim::Problem> inner, StudyMonitor* monitor,
                                       bool pairs) {
  auto* model_problem = dynamic_cast<optim::ModelProblem*>(inner.get());
  if (model_problem == nullptr) return inner;
  if (EvaluationCluster* cluster = ActiveCluster()) {
    inner.release();
    return std::make_unique<RemoteProblem>(std::unique_ptr<optim::ModelProblem>(model_problem),
                                           cluster, monitor->evaluation_timeout_s);
  }
  return pairs ? std::make_unique<TimedPairs>(std::move(inner), monitor) : std::move(inner);
}

std::unique_ptr<optim::Problem> ForThisRun(std::unique_ptr<optim::Problem> inner,
                                           StudyMonitor* monitor) {
  if (const auto* scenarios = dynamic_cast<const optim::ScenarioProblem*>(inner.get())) {
    return scenarios->WithPairs(Placed(scenarios->pairs().Clone(), monitor, true));
  }
  return Placed(std::move(inner), monitor, false);
}

}  // namespace

RecordingProblem::RecordingProblem(std::unique_ptr<optim::Problem> inner,
                                   const optim::DesignSpace* space, StudyMonitor* monitor)
    : ForwardingProblem(ForThisRun(std::move(inner), monitor)), space_(space), monitor_(monitor) {}

std::unique_ptr<optim::Problem> RecordingProblem::Clone() const {
  return std::make_unique<RecordingProblem>(inner().Clone(), space_, monitor_);
}

bool RecordingProblem::Replayed(const std::vector<double>& x, optim::FitnessResult* f) const {
  const auto hit =
      monitor_->replay.empty() ? monitor_->replay.end() : monitor_->replay.find(PointKey(x));
  if (hit == monitor_->replay.end()) return false;
  ++monitor_->replayed;
  *f = FromRecord(hit->second);
  UpdateBest(monitor_, *f, inner().objective_count());
  return true;
}

optim::FitnessResult RecordingProblem::Fitness(const std::vector<double>& x) const {
  optim::FitnessResult f;
  if (Replayed(x, &f)) return f;
  f = TimedFitness(inner(), x, monitor_);
  if (!f.evaluated()) return f;
  Store(x, f, f.wall_time_s, f.worker >= 0 ? f.worker : omp_get_thread_num());
  return f;
}

std::vector<optim::FitnessResult> RecordingProblem::BatchFitness(
    const std::vector<std::vector<double>>& points, const std::function<bool()>& stop) const {
  std::vector<optim::FitnessResult> results(points.size());
  std::vector<std::vector<double>> missing;
  std::vector<size_t> slots;
  for (size_t i = 0; i < points.size(); ++i) {
    if (Replayed(points[i], &results[i])) continue;
    missing.push_back(points[i]);
    slots.push_back(i);
  }
  auto computed = inner().BatchFitness(missing, stop);
  for (size_t j = 0; j < computed.size(); ++j) {
    optim::FitnessResult& f = computed[j];
    if (f.evaluated()) Store(missing[j], f, std::max(f.wall_time_s, 0.0), std::max(f.worker, 0));
    results[slots[j]] = std::move(f);
  }
  return results;
}

void RecordingProblem::Store(const std::vector<double>& x, optim::FitnessResult& f, double wall,
                             int thread) const {
  ++monitor_->evaluated;
  if (!f.ok()) ++monitor_->failed;
  UpdateBest(monitor_, f, inner().objective_count());
  if (monitor_->recorder != nullptr) {
    // This thread's record, refilled in place: its vectors and strings keep
    // their capacity, so recording a case allocates nothing in steady state
    // (allocations interleaved with the models' own slow their malloc).
    thread_local RecordedCase record;
    record.point.assign(x.begin(), x.end());
    const size_t inputs = space_ != nullptr ? space_->size() : 0;
    record.inputs.resize(inputs);
    for (size_t i = 0; i < inputs; ++i) {
      const optim::Variable& variable = space_->variables()[i];
      record.inputs[i].first = variable.key;
      record.inputs[i].second = variable.FromUnit(x[i]);
    }
    record.status = f.status;
    record.reason = f.reason;
    record.objective = f.objective;
    record.objectives.assign(f.objectives.begin(), f.objectives.end());
    record.constraints.assign(f.constraints.begin(), f.constraints.end());
    record.equalities.assign(f.equalities.begin(), f.equalities.end());
    record.wall_time_s = wall;
    record.thread = thread;
    monitor_->recorder->Record(record, &f.metrics);  // rendered here, in parallel
  }
  monitor_->MaybeReport();
}

}  // namespace railopt::runner
