// The time-domain car: 60 s of simulated running at a 1 ms output step, on one
// core (one realization, single-threaded), for the thesis design of
// studies/vehicle-time.toml with pneumatic actuators and with ideal ones.
// BM_TrackExcitation is the synthesis alone, BM_Integration the run on a
// ready track; BM_Realization both, the figure the speed target is about
// (the car's matrices and modal form, built once per evaluation, excluded).
#include <benchmark/benchmark.h>

#include <string>

#include <railopt/vehicle/vehicle_time_model.h>

namespace railopt::vehicle {
namespace {

const SourceLocation kHere{"<bench>", 1};

VehicleTimeDesign Design(bool pneumatic) {
  const VehicleTimeModel model;
  ParameterSet ps(&model.schema());
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string(pneumatic ? "pneumatic" : "ideal"), kHere);
  ps.Set("actuator.kf", 0.003, kHere);
  ps.Set("valve.max_area", 0.14, kHere);
  return TimeDesignFromParameters(ps);
}

void BM_TrackExcitation(benchmark::State& state) {
  const VehicleTimeDesign d = Design(true);
  const TimeDomainCar car(d.car, d.pneumatic, d.sim);
  for (auto _ : state) {
    const TrackExcitation track(car.matrices(), d.car.MakeTrack(), car.TrackOptions(1));
    benchmark::DoNotOptimize(track.Stroke(0, 0));
  }
}
BENCHMARK(BM_TrackExcitation)->Unit(benchmark::kMillisecond);

void BM_Integration(benchmark::State& state) {
  const VehicleTimeDesign d = Design(state.range(0) != 0);
  const TimeDomainCar car(d.car, d.pneumatic, d.sim);
  const TrackExcitation track(car.matrices(), d.car.MakeTrack(), car.TrackOptions(1));
  for (auto _ : state) benchmark::DoNotOptimize(car.Run(track).accel_g[0].RootMeanSquare());
}
BENCHMARK(BM_Integration)->ArgName("pneumatic")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_Realization(benchmark::State& state) {
  const VehicleTimeDesign d = Design(state.range(0) != 0);
  const TimeDomainCar car(d.car, d.pneumatic, d.sim);
  for (auto _ : state) {
    const TrackExcitation track(car.matrices(), d.car.MakeTrack(), car.TrackOptions(1));
    benchmark::DoNotOptimize(car.Run(track).accel_g[0].RootMeanSquare());
  }
}
BENCHMARK(BM_Realization)->ArgName("pneumatic")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace railopt::vehicle
BENCHMARK_MAIN();
