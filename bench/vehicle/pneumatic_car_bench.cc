// One evaluation of the car with linearized pneumatic actuators against the
// same evaluation with ideal actuators (same gains, same grid, no critical
// speed), timed in alternation inside one benchmark so that host noise falls
// on both: the counter `ratio` is pneumatic time / ideal time. Designs: the
// thesis design and 64 designs drawn (fixed seed) from the box of
// studies/pareto-full-car-pneumatic.toml (most of which saturate: one more
// eigenvalue solve at the converged gain).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

const SourceLocation kHere{"<bench>", 1};

ParameterSet Design(const VehicleModel& model, double cv, double ca, double kf, double area,
                    double bandwidth, double dead) {
  ParameterSet ps(&model.schema());
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string("pneumatic"), kHere);
  ps.Set("solver.compute_critical_speed", false, kHere);
  ps.Set("control.cv", cv, kHere);
  ps.Set("control.ca", ca, kHere);
  ps.Set("actuator.kf", kf, kHere);
  ps.Set("valve.max_area", area, kHere);
  ps.Set("valve.bandwidth_hz", bandwidth, kHere);
  ps.Set("actuator.dead_volume", dead, kHere);
  return ps;
}

enum class Set { kThesis, kUnsaturated, kStudyBox };

std::vector<ParameterSet> Designs(const VehicleModel& model, Set set) {
  // The thesis design; with Table 4.5.4's 1 in^2 valve it never saturates.
  std::vector<ParameterSet> out = {
      Design(model, 9000, 400, 0.003, set == Set::kUnsaturated ? 1.0 : 0.14, 0.0, 0.0)};
  if (set != Set::kStudyBox) return out;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto log_between = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  for (int i = 0; i < 64; ++i) {
    const double cv = 30000 * u(rng), ca = 3000 * u(rng), kf = log_between(3e-5, 3e-2);
    const double area = 0.02 + 0.48 * u(rng), bw = log_between(2.0, 300.0);
    out.push_back(Design(model, cv, ca, kf, area, bw, 1.0 + 149.0 * u(rng)));
  }
  return out;
}

void PneumaticOverIdeal(benchmark::State& state, Set set) {
  const VehicleModel model;
  std::vector<ParameterSet> pneumatic = Designs(model, set), ideal = pneumatic;
  for (ParameterSet& ps : ideal) ps.Set("actuator.dynamics", std::string("ideal"), kHere);
  using Clock = std::chrono::steady_clock;
  double t_pn = 0.0, t_id = 0.0;
  long failed = 0;
  for (auto _ : state) {
    for (size_t i = 0; i < pneumatic.size(); ++i) {
      const auto t0 = Clock::now();
      const Evaluation a = model.Evaluate(ideal[i], {});
      const auto t1 = Clock::now();
      const Evaluation b = model.Evaluate(pneumatic[i], {});
      const auto t2 = Clock::now();
      benchmark::DoNotOptimize(a);
      failed += b.ok() ? 0 : 1;
      t_id += std::chrono::duration<double>(t1 - t0).count();
      t_pn += std::chrono::duration<double>(t2 - t1).count();
    }
  }
  const double n = static_cast<double>(state.iterations() * pneumatic.size());
  state.counters["ideal_us"] = 1e6 * t_id / n;
  state.counters["pneumatic_us"] = 1e6 * t_pn / n;
  state.counters["ratio"] = t_pn / t_id;
  state.counters["failed_share"] = static_cast<double>(failed) / n;
}
void BM_PneumaticOverIdealThesisDesign(benchmark::State& state) {
  PneumaticOverIdeal(state, Set::kThesis);
}
BENCHMARK(BM_PneumaticOverIdealThesisDesign)->Unit(benchmark::kMillisecond);
void BM_PneumaticOverIdealUnsaturated(benchmark::State& state) {
  PneumaticOverIdeal(state, Set::kUnsaturated);
}
BENCHMARK(BM_PneumaticOverIdealUnsaturated)->Unit(benchmark::kMillisecond);
void BM_PneumaticOverIdealStudyBox(benchmark::State& state) {
  PneumaticOverIdeal(state, Set::kStudyBox);
}
BENCHMARK(BM_PneumaticOverIdealStudyBox)->Unit(benchmark::kMillisecond);

// The pneumatic evaluation alone (for profiles): the thesis design.
void BM_PieceEvaluateThesisDesign(benchmark::State& state) {
  const VehicleModel model;
  const ParameterSet ps = Designs(model, Set::kThesis)[0];
  for (auto _ : state) benchmark::DoNotOptimize(model.Evaluate(ps, {}));
}
BENCHMARK(BM_PieceEvaluateThesisDesign)->Unit(benchmark::kMicrosecond);

// Pieces of one pneumatic evaluation (the thesis design).
void BM_PieceActuatorBandwidth(benchmark::State& state) {
  const VehicleModel model;
  const VehicleDesign d = DesignFromParameters(Designs(model, Set::kThesis)[0]);
  const pneumatic::LinearActuator& actuator = *d.pneumatic;
  for (auto _ : state) benchmark::DoNotOptimize(actuator.BandwidthHz(0.97));
}
BENCHMARK(BM_PieceActuatorBandwidth)->Unit(benchmark::kMicrosecond);
void BM_PieceSpectralAbscissaAtGain(benchmark::State& state) {
  const VehicleModel model;
  const VehicleDesign d = DesignFromParameters(Designs(model, Set::kThesis)[0]);
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  const Actuator a = VehicleActuatorOf(*d.pneumatic, 0.97);
  for (auto _ : state) benchmark::DoNotOptimize(SpectralAbscissa(StateMatrix(m, d.Gains(m), a)));
}
BENCHMARK(BM_PieceSpectralAbscissaAtGain)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace railopt::vehicle

BENCHMARK_MAIN();
