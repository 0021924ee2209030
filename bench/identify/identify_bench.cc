// Fitting five parameters (conicity, k_py, k_px, c_sy, track scale) to two
// channels (front and rear lateral acceleration) at two speeds (60 and 80 mph),
// 193 Welch bins each (0.4-10 Hz at 0.05 Hz), from synthetic ride tests
// (tests/identify/synthetic_ride.h). The target is convergence in under 2 s on
// one core. Data generation is outside the timed loop.
#include <benchmark/benchmark.h>

#include "synthetic_ride.h"
#include <railopt/identify/identify.h>
#include <railopt/vehicle/vehicle_spectra_adapter.h>

namespace railopt::identify {
namespace {

using testing::MakeVehicleSpectralModel;
const ParameterSchema& Schema() { return testing::VehicleParameterSchema(); }

FitRun MakeRun(double speed_mph, std::uint64_t seed) {
  ParameterSet truth(&Schema());
  truth.Set("operation.speed_mph", speed_mph, {});
  truth.Set("vehicle.conicity", 0.1, {});
  truth.Set("vehicle.kpy", 170000.0, {});
  truth.Set("vehicle.kpx", 300000.0, {});
  testing::SyntheticRideOptions options;
  options.seed = seed;
  options.samples = 1 << 15;  // 819 s at 40 Hz
  options.noise_psd = {1e-10, 1e-10};
  signal::WelchOptions welch;
  welch.resolution_hz = 0.05;  // 20 s segments, 50 % overlap
  const signal::MeasuredPsd psd = testing::RideTestPsd(
      testing::SynthesizeRideTest(vehicle::DesignFromParameters(truth), options), welch);
  FitRun run{.name = std::to_string(static_cast<int>(speed_mph)) + "mph",
             .base = truth,
             .frequency_hz = {},
             .channels = {},
             .edof = psd.edof,
             .source = "synthetic"};
  std::vector<size_t> rows;
  for (size_t k = 0; k < psd.frequency_hz.size(); ++k) {
    if (psd.frequency_hz[k] >= 0.399 && psd.frequency_hz[k] <= 10.001) {
      rows.push_back(k);
      run.frequency_hz.push_back(psd.frequency_hz[k]);
    }
  }
  for (const char* name : {"front_accel_g", "rear_accel_g"}) {
    FitChannel channel{name, name, {}};
    for (size_t k : rows) channel.measured.push_back(psd.Find(name)->values[k]);
    run.channels.push_back(std::move(channel));
  }
  return run;
}

void BM_IdentifyFiveParametersTwoChannelsTwoSpeeds(benchmark::State& state) {
  const std::vector<FitRun> runs = {MakeRun(60.0, 11), MakeRun(80.0, 12)};
  const std::vector<FitParameter> parameters = {{"vehicle.conicity", 0.02, 0.3, 0.05, true, {}},
                                                {"vehicle.kpy", 5e4, 2e6, 4.8e5, true, {}},
                                                {"vehicle.kpx", 5e4, 2e6, 9.6e5, true, {}},
                                                {"vehicle.csy", 100.0, 1e4, 1200.0, true, {}},
                                                {"track.scale", 0.1, 10.0, 1.0, true, {}}};
  IdentifyOptions options;
  options.threads = 1;
  const auto model = MakeVehicleSpectralModel();
  IdentifySummary summary;
  for (auto _ : state) {
    summary = Identify(*model, runs, parameters, options);
    benchmark::DoNotOptimize(summary.final_cost);
  }
  state.counters["iterations"] = summary.iterations;
  state.counters["model_evaluations"] = summary.model_evaluations;
  state.counters["bins_per_channel"] = static_cast<double>(runs[0].frequency_hz.size());
  state.counters["converged"] = summary.converged ? 1.0 : 0.0;
  state.SetLabel(summary.converged ? "converged" : "NOT converged");
}
BENCHMARK(BM_IdentifyFiveParametersTwoChannelsTwoSpeeds)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace railopt::identify

BENCHMARK_MAIN();
