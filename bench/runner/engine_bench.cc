// The design engine's speed: parallel efficiency of batches of model
// evaluations on 1 and 2 threads, and a two-variable constrained gain
// optimization on the vehicle model. Run on an otherwise idle machine:
//   build/bench/runner/railopt_engine_bench --benchmark_repetitions=5
// Parallel efficiency = time(1 thread) / (2 * time(2 threads)).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <railopt/optim/batch_evaluator.h>
#include <railopt/optim/design_space.h>
#include <railopt/optim/model_problem.h>
#include <railopt/runner/record/recorder.h>
#include <railopt/runner/study/run.h>
#include <railopt/runner/study/study_file.h>

namespace railopt {
namespace {

std::string Source(const std::string& relative) {
  return std::string(RAILOPT_SOURCE_DIR) + "/" + relative;
}

double ProcessCpuSeconds() {  // user + system, all threads
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

std::unique_ptr<optim::ModelProblem> MakeProblem(const std::string& study,
                                                 const std::vector<std::string>& sets,
                                                 std::vector<optim::Variable> variables,
                                                 const std::string& metric) {
  std::vector<runner::Assignment> overrides;
  for (const auto& s : sets) overrides.push_back(runner::ParseOverride(s));
  auto resolved = runner::Resolve(runner::LoadModelStudy(Source(study)), overrides);
  const ParameterSet base = resolved.parameters;
  return std::make_unique<optim::ModelProblem>(
      std::move(resolved.model), base, optim::DesignSpace(std::move(variables)),
      std::vector<optim::ObjectiveTerm>{{metric, 1.0, 1.0, {}}},
      std::vector<optim::MetricConstraint>{});
}

void BM_VehicleBatch1000(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const auto problem = MakeProblem(
      "studies/vehicle.toml",
      {"control.law=local", "actuator.dynamics=lag1", "solver.compute_critical_speed=false"},
      {{"control.cv", 0.0, 30000.0, {}, {}},
       {"control.ca", 0.0, 3000.0, {}, {}},
       {"actuator.bandwidth_hz", 1.0, 20.0, optim::Variable::Scale::kLog, {}}},
      "rms_front_accel_g");
  const auto points = optim::LatinHypercube(1000, 3, 1);
  const optim::BatchEvaluator evaluator(*problem, threads);
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate(points));
  state.counters["evaluations_per_s"] =
      benchmark::Counter(1000.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_VehicleBatch1000)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_AirmassBatch1000(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const auto problem =
      MakeProblem("studies/airmass.toml", {"sim.integrator=dysys-rk4", "sim.dt=0.001"},
                  {{"actuator.kf", 0.00005, 0.003, optim::Variable::Scale::kLog, {}},
                   {"valve.max_area", 0.05, 0.3, {}, {}}},
                  "rms_accel_g");
  const auto points = optim::LatinHypercube(1000, 2, 1);
  const optim::BatchEvaluator evaluator(*problem, threads);
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate(points));
  state.counters["evaluations_per_s"] =
      benchmark::Counter(1000.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_AirmassBatch1000)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// studies/optimize-gains.toml: Cv, Ca under the bump-stop bound, 8 COBYLA starts.
void BM_GainOptimization(benchmark::State& state) {
  runner::RunOptions options;
  options.show_progress = false;
  options.threads = static_cast<int>(state.range(0));
  long evaluations = 0;
  for (auto _ : state) {
    const auto result = runner::RunStudy(Source("studies/optimize-gains.toml"), options);
    evaluations = (*result.summary)["evaluations"].get<long>();
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_GainOptimization)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// What recording one case costs the evaluation thread (rendering its
// columns and queueing them; the writer thread commits meanwhile), for a case
// shaped like the vehicle's: 3 inputs, 24 metrics, 2 objectives.
void BM_RecorderRecordCase(benchmark::State& state) {
  const std::string dir = "/tmp/railopt-bench-record";
  std::filesystem::remove_all(dir);
  runner::RecorderMetadata meta;
  meta.kind = "pareto";
  auto recorder = runner::CaseRecorder::Create(dir, meta, true);
  runner::RecordedCase record;
  record.inputs = {{"control.cv", 5631.1799933831335},
                   {"control.ca", 2567.4767200030474},
                   {"actuator.bandwidth_hz", 3.780593615587897}};
  for (int i = 0; i < 24; ++i) {
    record.metrics.Add("rms_metric_number_" + std::to_string(i) + "_g", 0.019074415450445782 * i);
  }
  record.objectives = {0.019074415450445782, 4.3530061093819095};
  double u = 0.0;
  for (auto _ : state) {
    u += 1e-7;
    record.point = {u, 0.8558255733343492, 0.5484126668239196};
    recorder->Record(record);
  }
  recorder->Flush();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RecorderRecordCase);

// A two-objective vehicle Pareto study of 20,000 evaluations, with
// (recorder:1) and without (recorder:0) the case recorder; the recorder's cost
// is the difference.
void BM_VehicleParetoStudy20k(benchmark::State& state) {
  const bool record = state.range(0) != 0;
  const std::string dir = "/tmp/railopt-bench-pareto";
  const std::string study = dir + "/pareto.toml";
  std::filesystem::create_directories(dir);
  std::ofstream(study)
      << "[study]\nkind = \"pareto\"\nmodel = \"" << Source("studies/vehicle.toml")
      << "\"\nset = { \"control.law\" = \"local\", \"actuator.dynamics\" = \"lag1\", "
         "\"solver.compute_critical_speed\" = false }\n"
         "[[variables]]\nkey = \"control.cv\"\nlower = 0.0\nupper = 30000.0\n"
         "[[variables]]\nkey = \"control.ca\"\nlower = 0.0\nupper = 3000.0\n"
         "[[variables]]\nkey = \"actuator.bandwidth_hz\"\nlower = 0.5\nupper = 20.0\n"
         "scale = \"log\"\n"
         "[objectives]\nmetrics = [\"rms_front_accel_g\", \"avg_power_kw\"]\n"
         "reference_point = [0.1, 12.0]\n"
         "[optimizer]\nmethod = \"nsga2\"\npopulation = 100\nmax_evaluations = 20000\n"
         "seed = 1\n";
  runner::RunOptions options;
  options.show_progress = false;
  options.threads = 2;
  if (record) {
    options.out_dir = dir + "/out";
    options.overwrite = true;
  }
  double hypervolume = 0.0;
  double writer = 0.0, render = 0.0;
  const double cpu_before = ProcessCpuSeconds();
  for (auto _ : state) {
    const auto result = runner::RunStudy(study, options);
    hypervolume = (*result.summary)["hypervolume"].get<double>();
    if (record && result.record) {
      writer = result.record->writer_cpu_s;
      render = result.record->render_s;
    }
  }
  state.counters["hypervolume"] = hypervolume;
  if (record) {
    // The recorder's own CPU (writer thread, rendering on the evaluation
    // threads) as a share of the process's CPU over the run: the direct cost,
    // which host noise scales alike in numerator and denominator.
    const double process_cpu_s = ProcessCpuSeconds() - cpu_before;
    state.counters["writer_cpu_s"] = writer;
    state.counters["render_s"] = render;
    state.counters["process_cpu_s"] = process_cpu_s;
    state.counters["recorder_cpu_share_pct"] = 100.0 * (writer + render) / process_cpu_s;
  }
}
BENCHMARK(BM_VehicleParetoStudy20k)
    ->ArgName("recorder")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace railopt

BENCHMARK_MAIN();
