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

#include <railopt/vehicle/modal_response.h>
#include <railopt/vehicle/pneumatic_car.h>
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
  double iterations = 0.0;
  for (auto _ : state) {
    for (size_t i = 0; i < pneumatic.size(); ++i) {
      const auto t0 = Clock::now();
      const Evaluation a = model.Evaluate(ideal[i], {});
      const auto t1 = Clock::now();
      const Evaluation b = model.Evaluate(pneumatic[i], {});
      const auto t2 = Clock::now();
      benchmark::DoNotOptimize(a);
      failed += b.ok() ? 0 : 1;
      if (const double* it = b.metrics.Find("equivalent_linearization_iterations"))
        iterations += *it;
      t_id += std::chrono::duration<double>(t1 - t0).count();
      t_pn += std::chrono::duration<double>(t2 - t1).count();
    }
  }
  const double n = static_cast<double>(state.iterations() * pneumatic.size());
  state.counters["ideal_us"] = 1e6 * t_id / n;
  state.counters["pneumatic_us"] = 1e6 * t_pn / n;
  state.counters["ratio"] = t_pn / t_id;
  state.counters["failed_share"] = static_cast<double>(failed) / n;
  state.counters["iterations"] = iterations / n;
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

// The stages of one pneumatic evaluation of the thesis design, for profiles:
// the decomposition of the small-signal loop, the recorded sweep, one moment
// pass of the linearization (a unit injection), the PSDs under it.
struct Stages {
  VehicleDesign d;
  LateralMatrices m;
  ClosedLoop cl;
  std::vector<double> f_hz;
  explicit Stages(const VehicleModel& model)
      : d(DesignFromParameters(Designs(model, Set::kThesis)[0])) {
    d.actuator = VehicleActuatorOf(*d.pneumatic, 1.0, d.CommandFilter());
    m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    cl = BuildClosedLoop(m, d.Gains(m), d.actuator);
    f_hz = d.grid.Build();
  }
  // The small-signal loop's recorded sweep, its injections included.
  ResponseSweep Sweep(const ModalResponse& modal) const {
    ResponseSweep sweep;
    modal.Record(d.MakeTrack(), f_hz, &sweep, d.CommandNoisePsd());
    modal.RecordInjections(&sweep);
    return sweep;
  }
};
void BM_StageDecompose(benchmark::State& state) {
  const Stages s{VehicleModel{}};
  for (auto _ : state) benchmark::DoNotOptimize(ModalResponse(s.m, s.cl));
  state.counters["states"] = static_cast<double>(s.cl.a.rows());
  state.counters["points"] = static_cast<double>(s.f_hz.size());
}
BENCHMARK(BM_StageDecompose)->Unit(benchmark::kMicrosecond);
void BM_StageRecord(benchmark::State& state) {
  const Stages s{VehicleModel{}};
  const ModalResponse modal(s.m, s.cl);
  ResponseSweep sweep;
  for (auto _ : state) {
    modal.Record(s.d.MakeTrack(), s.f_hz, &sweep, s.d.CommandNoisePsd());
    modal.RecordInjections(&sweep);
  }
}
BENCHMARK(BM_StageRecord)->Unit(benchmark::kMicrosecond);
Injection SomeInjection(const pneumatic::LinearActuator& a) {
  pneumatic::ActuatorGains g = a.SmallSignalGains();
  g.valve_gain = 0.5;
  g.flow_gain *= 0.8;
  Injection inj;
  inj.truck[0] = inj.truck[1] = a.InjectionAt(g);
  return inj;
}
void BM_StageMoments(benchmark::State& state) {
  const Stages s{VehicleModel{}};
  const ModalResponse modal(s.m, s.cl);
  const ResponseSweep sweep = s.Sweep(modal);
  const Injection inj = SomeInjection(*s.d.pneumatic);
  for (auto _ : state) benchmark::DoNotOptimize(RowMoments(sweep, inj));
}
BENCHMARK(BM_StageMoments)->Unit(benchmark::kMicrosecond);
void BM_StageFormPsds(benchmark::State& state) {
  const Stages s{VehicleModel{}};
  const ModalResponse modal(s.m, s.cl);
  const ResponseSweep sweep = s.Sweep(modal);
  const Injection inj = SomeInjection(*s.d.pneumatic);
  OutputPsds psd;
  for (auto _ : state) modal.FormPsds(sweep, inj, &psd);
}
BENCHMARK(BM_StageFormPsds)->Unit(benchmark::kMicrosecond);
void BM_StageAbscissaUnder(benchmark::State& state) {
  const Stages s{VehicleModel{}};
  const ModalResponse modal(s.m, s.cl);
  const Injection inj = SomeInjection(*s.d.pneumatic);
  for (auto _ : state) benchmark::DoNotOptimize(modal.SpectralAbscissaUnder(inj));
}
BENCHMARK(BM_StageAbscissaUnder)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace railopt::vehicle

BENCHMARK_MAIN();
