// Speed requirements of the vehicle model: one full evaluation of an active
// design (all indices, rms converged to 0.1 %) <= 0.5 ms; a critical-speed
// search <= 0.3 ms.
#include <benchmark/benchmark.h>

#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

VehicleDesign ActiveDesign() {
  VehicleDesign d;  // Table 3.4.1 car, 100 mph, class 6
  d.local_control = true;
  d.actuator.kind = Actuator::Kind::kLag1;
  d.actuator.bandwidth_hz = 3.0;
  return d;
}

// Everything except the critical-speed search (the optimizer's inner call).
void BM_EvaluateActiveNoCriticalSpeed(benchmark::State& state) {
  VehicleDesign d = ActiveDesign();
  d.compute_critical_speed = false;
  for (auto _ : state) benchmark::DoNotOptimize(VehicleModel::EvaluateDesign(d, {}));
}
BENCHMARK(BM_EvaluateActiveNoCriticalSpeed)->Unit(benchmark::kMicrosecond);

// The full contract evaluation, critical speed included.
void BM_EvaluateActiveFull(benchmark::State& state) {
  const VehicleDesign d = ActiveDesign();
  for (auto _ : state) benchmark::DoNotOptimize(VehicleModel::EvaluateDesign(d, {}));
}
BENCHMARK(BM_EvaluateActiveFull)->Unit(benchmark::kMicrosecond);

// The critical-speed search by continuation (the default), and by the
// bracket scan and Brent search it replaced (the *Scan variants, for the
// before/after figures in one run).
void CriticalSpeedOf(benchmark::State& state, VehicleDesign d, CriticalSpeedMethod method) {
  d.critical.method = method;
  CriticalSpeedResult r;
  for (auto _ : state) {
    r = DesignCriticalSpeed(d);
    benchmark::DoNotOptimize(r);
  }
  state.counters["eigen_solves"] = r.evaluations;
  state.counters["tracking_lu"] = r.tracking_factorizations;
}
VehicleDesign PassiveDesign() { return VehicleDesign{}; }

void BM_CriticalSpeedPassive(benchmark::State& state) {
  CriticalSpeedOf(state, PassiveDesign(), CriticalSpeedMethod::kContinuation);
}
BENCHMARK(BM_CriticalSpeedPassive)->Unit(benchmark::kMicrosecond);
void BM_CriticalSpeedPassiveScan(benchmark::State& state) {
  CriticalSpeedOf(state, PassiveDesign(), CriticalSpeedMethod::kScan);
}
BENCHMARK(BM_CriticalSpeedPassiveScan)->Unit(benchmark::kMicrosecond);

void BM_CriticalSpeedActiveLag1(benchmark::State& state) {
  CriticalSpeedOf(state, ActiveDesign(), CriticalSpeedMethod::kContinuation);
}
BENCHMARK(BM_CriticalSpeedActiveLag1)->Unit(benchmark::kMicrosecond);
void BM_CriticalSpeedActiveLag1Scan(benchmark::State& state) {
  CriticalSpeedOf(state, ActiveDesign(), CriticalSpeedMethod::kScan);
}
BENCHMARK(BM_CriticalSpeedActiveLag1Scan)->Unit(benchmark::kMicrosecond);

// The frequency response alone (modal path: eigendecomposition + loop), and
// the reference direct solve it replaced.
void FrequencyLoop(benchmark::State& state, ResponseMethod method) {
  const VehicleDesign d = ActiveDesign();
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s);
  const ControlGains g = d.Gains(m);
  const track::TrackInput tr = d.MakeTrack();
  const std::vector<double> f = d.grid.Build();
  OutputPsds out;
  for (auto _ : state) {
    ComputeOutputPsds(m, g, d.actuator, tr, f, &out, method);
    benchmark::DoNotOptimize(out.psd[0].data());
  }
  state.counters["points"] = static_cast<double>(f.size());
}
void BM_FrequencyLoopOnly(benchmark::State& state) { FrequencyLoop(state, ResponseMethod::kAuto); }
BENCHMARK(BM_FrequencyLoopOnly)->Unit(benchmark::kMicrosecond);
void BM_FrequencyLoopDirect(benchmark::State& state) {
  FrequencyLoop(state, ResponseMethod::kDirect);
}
BENCHMARK(BM_FrequencyLoopDirect)->Unit(benchmark::kMicrosecond);

// One eigenvalue-only solve of the 32-state lag1 closed loop (the unit of the
// critical-speed search).
void BM_SpectralAbscissaLag1(benchmark::State& state) {
  const VehicleDesign d = ActiveDesign();
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s);
  const Eigen::MatrixXd a = StateMatrix(m, d.Gains(m), d.actuator);
  for (auto _ : state) benchmark::DoNotOptimize(SpectralAbscissa(a));
}
BENCHMARK(BM_SpectralAbscissaLag1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace railopt::vehicle

BENCHMARK_MAIN();
