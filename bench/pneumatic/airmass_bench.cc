#include <benchmark/benchmark.h>

#include <railopt/pneumatic/single_mass.h>

namespace railopt::pneumatic {
namespace {

void Run(benchmark::State& state, IntegratorKind integrator, double dt) {
  SingleMassOptions options;  // AIRMASS.FOR's case, kf = 0.0003, 6.3 s
  options.integrator = integrator;
  options.dt = dt;
  long rhs = 0, steps = 0;
  for (auto _ : state) {
    const SingleMassResult result = SimulateSingleMass(options);
    benchmark::DoNotOptimize(result.accel.Rms());
    rhs = result.integration.rhs_evaluations;
    steps = result.integration.accepted_steps;
  }
  state.counters["rhs_evaluations"] = static_cast<double>(rhs);
  state.counters["steps"] = static_cast<double>(steps);
}

void BM_AirmassDysysRk4_1ms(benchmark::State& state) {
  Run(state, IntegratorKind::kDysysRk4, 0.001);
}
void BM_AirmassDysysRk4_0p5ms(benchmark::State& state) {
  Run(state, IntegratorKind::kDysysRk4, 0.0005);
}
void BM_AirmassAdaptive_1msSamples(benchmark::State& state) {
  Run(state, IntegratorKind::kAdaptive, 0.001);
}

BENCHMARK(BM_AirmassDysysRk4_1ms)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_AirmassDysysRk4_0p5ms)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_AirmassAdaptive_1msSamples)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace railopt::pneumatic

BENCHMARK_MAIN();
