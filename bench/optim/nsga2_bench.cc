// Cost of the multi-objective machinery itself. Target: a 20,000
// evaluation study of a 0.5 ms model finishes in < 60 s on 2 cores, so the
// algorithm's own cost per evaluation must be negligible against 0.5 ms.
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>
#include <thread>

#include "pareto_problems.h"
#include <railopt/optim/epsilon_constraint.h>
#include <railopt/optim/nsga2.h>
#include <railopt/optim/pareto.h>

namespace railopt::optim {
namespace {

// ZDT1 whose every evaluation also takes `seconds` of wall time, like a model
// evaluation: busy (it occupies its core as a real model would, so other
// processes on the machine slow it down) or sleeping (not slowed by the
// machine's load, but sleep_until overshoots by the kernel's wake-up latency:
// measured ~0.25 ms per call here, so its ideal is above 5 s too).
class SlowZdt1 final : public Problem {
 public:
  SlowZdt1(double seconds, bool busy) : seconds_(seconds), busy_(busy) {}
  std::string name() const override { return "slow-zdt1"; }
  size_t dimension() const override { return inner_.dimension(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  size_t objective_count() const override { return 2; }
  FitnessResult Fitness(const std::vector<double>& x) const override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds_);
    if (!busy_) std::this_thread::sleep_until(until);
    while (std::chrono::steady_clock::now() < until) {
    }
    return inner_.Fitness(x);
  }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::unique_ptr<Problem> Clone() const override {
    return std::make_unique<SlowZdt1>(seconds_, busy_);
  }

 private:
  double seconds_;
  bool busy_;
  testing::Zdt1 inner_{30};
};

// NSGA-II on ZDT1 (30 variables; the evaluation itself costs ~50 ns), one
// thread: the time per evaluation is the algorithm's overhead (variation,
// non-dominated sorting, crowding, bookkeeping).
void BM_Nsga2OverheadPerEvaluation(benchmark::State& state) {
  testing::Zdt1 problem(30);
  Nsga2Options options;
  options.population = static_cast<int>(state.range(0));
  options.max_evaluations = 20000;
  options.threads = 1;
  options.reference_point = {1.1, 1.1};
  int evaluations = 0;
  for (auto _ : state) {
    const auto summary = MinimizeNsga2(problem, options);
    benchmark::DoNotOptimize(summary.hypervolume);
    evaluations = summary.evaluations;
  }
  // Shown in seconds per evaluation (e.g. "4u" = 4 microseconds).
  state.counters["per_evaluation"] = benchmark::Counter(
      static_cast<double>(evaluations),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Nsga2OverheadPerEvaluation)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

// The study shape: 20,000 evaluations of a 0.5 ms model on 2 threads.
// Ideal: 20,000 * 0.5 ms / 2 = 5.0 s; the rest is overhead, load imbalance
// and (busy model, arg 1) other processes on the cores.
void BM_Nsga2Study20kEvaluationsOf0p5msModel(benchmark::State& state) {
  SlowZdt1 problem(0.5e-3, state.range(0) == 1);
  Nsga2Options options;
  options.population = 100;
  options.max_evaluations = 20000;
  options.threads = 2;
  for (auto _ : state) {
    const auto summary = MinimizeNsga2(problem, options);
    benchmark::DoNotOptimize(summary.front.size());
    state.counters["ideal_s"] = 20000 * 0.5e-3 / 2;
    state.counters["wall_s"] = summary.wall_time_s;
  }
}
BENCHMARK(BM_Nsga2Study20kEvaluationsOf0p5msModel)
    ->ArgName("busy")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

std::vector<FitnessResult> RandomResults(size_t count, size_t m) {
  std::mt19937_64 generator(1);
  std::vector<FitnessResult> results(count);
  for (auto& r : results) {
    r.objectives.resize(m);
    for (auto& f : r.objectives) f = static_cast<double>(generator() >> 11) * 0x1.0p-53;
  }
  return results;
}

// One NSGA-II survival sort: 2 x population individuals.
void BM_NonDominatedSort(benchmark::State& state) {
  const auto results = RandomResults(static_cast<size_t>(state.range(0)), 2);
  for (auto _ : state) benchmark::DoNotOptimize(NonDominatedSort(results, 1e-6));
}
BENCHMARK(BM_NonDominatedSort)->Arg(200)->Arg(400);

// Hypervolume of a front of N mutually non-dominated points (on the simplex).
void BM_Hypervolume(benchmark::State& state) {
  const size_t m = static_cast<size_t>(state.range(1));
  auto points = RandomResults(static_cast<size_t>(state.range(0)), m);
  std::vector<std::vector<double>> front;
  for (auto& r : points) {
    double sum = 0.0;
    for (double f : r.objectives) sum += f;
    for (double& f : r.objectives) f /= sum;
    front.push_back(r.objectives);
  }
  const std::vector<double> reference(m, 1.1);
  for (auto _ : state) benchmark::DoNotOptimize(Hypervolume(front, reference));
}
BENCHMARK(BM_Hypervolume)->Args({1000, 2})->Args({200, 3})->Args({1000, 3});

// The archive front of a 20,000-evaluation study.
void BM_FrontOf20kEvaluations(benchmark::State& state) {
  const auto results = RandomResults(20000, 2);
  std::vector<std::vector<double>> points(results.size(), std::vector<double>(4, 0.5));
  for (auto _ : state) {
    benchmark::DoNotOptimize(ParetoFront::FromEvaluations(points, results, 1e-6).size());
  }
}
BENCHMARK(BM_FrontOf20kEvaluations)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace railopt::optim

BENCHMARK_MAIN();
