// The accelerometers' noise fed back through the ride controller
// (sensor.accel_noise_g, docs/vehicle.md "Accelerometer noise"): the same
// response on every frequency-domain path, added uncorrelated to the
// track's, the frequency and time domains alike on the noise alone, and
// nothing changed with the noise off.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/modal_response.h>
#include <railopt/vehicle/pneumatic_car.h>
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>

#include <gtest/gtest.h>
#include "model_evaluation.h"
#include "test_constants.h"

namespace railopt::vehicle::sensor_noise_test {
namespace {

// The joint study's sensor chain: a 100 Hz 2-pole filter, 500 Hz sampling, 1 ms.
const Assignments kChain = {
    {"sensor.filter_hz", 100.0}, {"control.sample_hz", 500.0}, {"control.delay_ms", 1.0}};

Assignments With(Assignments a, const Assignments& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// The ride controller on, no critical-speed search, then `values`.
Assignments Local(const Assignments& values) {
  return With({{"control.law", std::string("local")}, {"solver.compute_critical_speed", false}},
              values);
}
ParameterSet Set(const Model& model, const Assignments& values) {
  return ParametersOf(model, Local(values));
}
Metrics Evaluated(const Model& model, const Assignments& values) {
  return EvaluateOk(model, Local(values));
}

// The pneumatic thesis design (Table 4.5.1's airspring, k_f 0.003) with a spool of
// `bandwidth_hz` (0: instantaneous; 20 and 30 Hz spools are unstable behind the joint
// study's chain at the thesis gains, 60 Hz is not).
Assignments Pneumatic(double max_area, double bandwidth_hz = 0.0) {
  return {{"actuator.dynamics", std::string("pneumatic")},
          {"actuator.kf", 0.003},
          {"valve.max_area", max_area},
          {"valve.bandwidth_hz", bandwidth_hz}};
}

double MeanSquare(const std::vector<double>& f, const std::vector<double>& psd) {
  return MeanSquareLogTrapezoid(f, psd);
}

TEST(SensorNoise, EveryFrequencyDomainPathGivesTheSameNoiseResponse) {
  // Noise alone (no track): the modal superposition against the direct solve
  // of eq 3.4.5 and against the closed loop's state-space solve, to rounding
  // (the tolerances of modal_response_test and pneumatic_car_test).
  const VehicleModel model;
  const track::TrackInput quiet(track::FraClass(6), 0.0);
  for (const char* dynamics : {"ideal", "lag1"}) {
    SCOPED_TRACE(dynamics);
    const VehicleDesign d =
        DesignFromParameters(Set(model, With(kChain, {{"actuator.dynamics", std::string(dynamics)},
                                                      {"sensor.accel_noise_g", 0.01}})));
    ASSERT_GT(d.CommandNoisePsd(), 0.0);
    const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    const std::vector<double> f = d.grid.Build();
    OutputPsds fast, direct;
    ComputeOutputPsds(m, d.Gains(m), d.actuator, quiet, f, &fast, ResponseMethod::kAuto,
                      d.CommandNoisePsd());
    ComputeOutputPsds(m, d.Gains(m), d.actuator, quiet, f, &direct, ResponseMethod::kDirect,
                      d.CommandNoisePsd());
    ASSERT_TRUE(fast.modal);
    for (int o = 0; o < kNumOutputs; ++o) {
      const double ms = MeanSquare(f, direct.psd[o]);
      EXPECT_GT(ms, 0.0) << OutputName(static_cast<Output>(o));
      EXPECT_NEAR(MeanSquare(f, fast.psd[o]) / ms, 1.0, 1e-6) << OutputName(static_cast<Output>(o));
    }
  }
  const VehicleDesign d = DesignFromParameters(
      Set(model, With(With(kChain, Pneumatic(0.14)), {{"sensor.accel_noise_g", 0.01}})));
  const pneumatic::LinearActuator& actuator = *d.pneumatic;
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  const std::vector<double> f = d.grid.Build();
  const double noise = d.CommandNoisePsd();
  const ClosedLoop at_one = BuildClosedLoop(m, d.Gains(m), d.actuator);
  const ModalResponse modal(m, at_one);
  ASSERT_TRUE(modal.ok());
  OutputPsds fast, direct;
  modal.Compute(quiet, f, &fast, noise);
  ComputeOutputPsdsOfClosedLoop(m, at_one, quiet, f, &direct, noise);
  for (int o = 0; o < kNumOutputs; ++o)
    EXPECT_NEAR(MeanSquare(f, fast.psd[o]) / MeanSquare(f, direct.psd[o]), 1.0, 1e-8)
        << OutputName(static_cast<Output>(o));
  for (int e = 0; e < kNumValveOutputs; ++e)
    EXPECT_NEAR(MeanSquare(f, fast.valve_psd[e]) / MeanSquare(f, direct.valve_psd[e]), 1.0, 1e-8)
        << "valve output " << e;
  // The statistical linearization's sweep: the loop at other gains by its
  // injections, noise included, equals a fresh decomposition there.
  ResponseSweep sweep;
  modal.Record(quiet, f, &sweep, noise);
  modal.RecordInjections(&sweep);
  ASSERT_EQ(sweep.kinds, int{kMaxInputKinds});
  pneumatic::ActuatorGains g = actuator.SmallSignalGains();
  g.valve_gain = 0.5;
  g.pressure = 107.0;
  g.flow_gain *= 0.86;
  Injection inj;
  inj.truck = {actuator.InjectionAt(g), actuator.InjectionAt(g)};
  const ModalResponse fresh_loop(
      m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, g, d.CommandFilter())));
  OutputPsds fresh, formed;
  fresh_loop.Compute(quiet, f, &fresh, noise);
  modal.FormPsds(sweep, inj, &formed);
  for (int o = 0; o < kNumOutputs; ++o)
    EXPECT_NEAR(MeanSquare(f, formed.psd[o]) / MeanSquare(f, fresh.psd[o]), 1.0, 1e-7)
        << OutputName(static_cast<Output>(o));
  const std::array<TruckMoments, 2> moments = RowMoments(sweep, inj);
  EXPECT_NEAR(moments[0].command / MeanSquare(f, fresh.valve_psd[kFrontValveCommand]), 1.0, 1e-7);
}

TEST(SensorNoise, ItsResponseAddsToTheTracksUncorrelated) {
  // The ideal and lagged cars are linear: mean square with track and noise =
  // the track's + the noise's alone (to rounding), and the noise's scales
  // with its mean square.
  const VehicleModel model;
  const char* const kMetrics[] = {"rms_front_accel_g", "rms_rear_accel_g", "rms_front_stroke_in",
                                  "rms_front_actuator_force_lb", "rms_rear_actuator_velocity_ft_s"};
  for (const char* dynamics : {"ideal", "lag1"}) {
    SCOPED_TRACE(dynamics);
    const Assignments car = With(kChain, {{"actuator.dynamics", std::string(dynamics)}});
    const Metrics track = Evaluated(model, car);
    const Metrics both = Evaluated(model, With(car, {{"sensor.accel_noise_g", 0.01}}));
    const Metrics noise =
        Evaluated(model, With(car, {{"sensor.accel_noise_g", 0.01}, {"track.scale", 0.0}}));
    const Metrics twice =
        Evaluated(model, With(car, {{"sensor.accel_noise_g", 0.02}, {"track.scale", 0.0}}));
    for (const char* name : kMetrics) {
      const double t = track.Get(name), n = noise.Get(name);
      EXPECT_GT(n, 0.0) << name;
      EXPECT_NEAR(both.Get(name) * both.Get(name) / (t * t + n * n), 1.0, 1e-9) << name;
      EXPECT_NEAR(twice.Get(name) / n, 2.0, 2e-9) << name;
    }
  }
  // A passive car has no controller for the noise to enter.
  const Metrics passive =
      Evaluated(model, {{"control.law", std::string("passive")}, {"sensor.accel_noise_g", 0.01}});
  const Metrics quiet = Evaluated(model, {{"control.law", std::string("passive")}});
  EXPECT_EQ(passive.Get("rms_front_accel_g"), quiet.Get("rms_front_accel_g"));
}

TEST(SensorNoise, OffLeavesBothModelsAsTheyWere) {
  // sensor.accel_noise_g = 0 takes the models' paths without noise: every
  // metric equal to the default's, bit for bit.
  const Assignments time_run = {{"sim.duration", 3.0},
                                {"sim.warmup", 1.0},
                                {"sim.dt", 0.001},
                                {"sim.substeps", std::int64_t{8}},
                                {"track.realizations", std::int64_t{2}}};
  const VehicleModel frequency;
  const VehicleTimeModel time;
  const std::vector<std::pair<const Model*, Assignments>> cases = {
      {&frequency, With(kChain, {{"actuator.dynamics", std::string("ideal")}})},
      {&frequency, With(kChain, Pneumatic(0.14))},
      {&time, With(With(kChain, time_run), {{"actuator.dynamics", std::string("lag1")}})},
      {&time, With(With(kChain, time_run), Pneumatic(0.14))}};
  for (const auto& [model, values] : cases) {
    const Metrics a = Evaluated(*model, values);
    const Metrics b = Evaluated(*model, With(values, {{"sensor.accel_noise_g", 0.0}}));
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      if (Metrics::IsAbsent(a.value(i))) {  // the same metrics absent
        EXPECT_TRUE(Metrics::IsAbsent(b.value(i))) << a.name(i);
      } else {
        EXPECT_EQ(a.value(i), b.value(i)) << a.name(i);
      }
    }
  }
}

// The noise alone in both domains (no track). Time: 6 realizations of 20 s
// after a 2 s warm-up at h = 0.125 ms (the noise held over a step has the
// frequency domain's density to 0.05 % at 100 Hz: sinc^2(f h)); frequency:
// the record's band, from 1 / 22 s (a record has nothing slower: the
// strokes' white low end would add 3 %) to 1 kHz, where the 2-pole filter
// leaves 0.03 % of the noise's power beyond it (at 200 Hz it would leave 3.7 %).
Assignments NoiseOnly(double noise_g) {
  return With(kChain, {{"track.scale", 0.0},
                       {"sensor.accel_noise_g", noise_g},
                       {"solver.f_min_hz", 1.0 / 22.0},
                       {"solver.f_max_hz", 1000.0},
                       {"sim.duration", 22.0},
                       {"sim.warmup", 2.0},
                       {"sim.dt", 0.001},
                       {"sim.substeps", std::int64_t{8}},
                       {"track.realizations", std::int64_t{6}},
                       {"track.seed", std::int64_t{3}}});
}

void ExpectAgreement(const Metrics& time, const Metrics& frequency, const std::string& metric,
                     double tolerance) {
  const double t = time.Get(metric), f = frequency.Get(metric);
  const double se = time.Get(metric + ".std_error");
  EXPECT_GT(f, 0.0) << metric;
  EXPECT_LE(std::abs(t - f), 2.0 * se + tolerance * f)
      << metric << ": time " << t << " +- " << se << ", frequency " << f;
}

TEST(SensorNoise, TheFrequencyAndTimeDomainsAgreeOnTheNoiseAlone) {
  const VehicleModel frequency;
  const VehicleTimeModel time;
  // The ideal actuator: both domains carry the same rational sensor chain,
  // so only the step-held noise's density (0.05 %) and the grid's end
  // (0.03 %) separate them: 1 % beyond 2 standard errors.
  {
    const Assignments ideal = With(NoiseOnly(0.01), {{"actuator.dynamics", std::string("ideal")}});
    const Metrics t = Evaluated(time, ideal), f = Evaluated(frequency, ideal);
    for (const char* metric :
         {"rms_front_accel_g", "rms_rear_accel_g", "rms_cg_accel_g", "rms_front_actuator_force_lb",
          "rms_rear_actuator_force_lb", "rms_front_stroke_in"})
      ExpectAgreement(t, f, metric, 0.01);
  }
  // The pneumatic car with a 1 in^2 valve (no saturation) and a 60 Hz spool:
  // the time domain samples truly, the frequency domain carries the [3/3]
  // Pade hold and delay (0.6 % of the passband, sensor_chain_test) and no
  // aliasing (the 2-pole filter leaves 2 % of the noise's power beyond the
  // 250 Hz Nyquist frequency, folded back into the band), and the actuator
  // is linearized (its flows: measured 1-2 % at this amplitude without a
  // sampler): 3 % beyond 2 standard errors. (An instantaneous spool behind
  // the true sampler turns the hold's staircase straight into valve area,
  // which no rational hold carries: its area reads 2.2 times the frequency
  // domain's, with or without the noise; docs/vehicle-time.md.)
  {
    const Assignments pn = With(NoiseOnly(0.003), Pneumatic(1.0, 60.0));
    const Metrics t = Evaluated(time, pn), f = Evaluated(frequency, pn);
    for (const char* metric :
         {"rms_front_accel_g", "rms_rear_accel_g", "rms_front_actuator_force_lb",
          "rms_rear_actuator_force_lb", "rms_front_valve_area_in2", "rms_rear_valve_area_in2"})
      ExpectAgreement(t, f, metric, 0.03);
  }
}

TEST(SensorNoise, RaisesTheValvesActivityAndTheFlow) {
  // The thesis design with the joint study's chain on class 6 track: the
  // command noise adds valve area, saturation and flow to the linearization.
  const VehicleModel model;
  const Assignments car = With(kChain, Pneumatic(0.14));
  const Metrics quiet = Evaluated(model, car);
  const Metrics noisy = Evaluated(model, With(car, {{"sensor.accel_noise_g", 0.01}}));
  for (const char* metric :
       {"rms_valve_area_in2", "valve_saturation_fraction", "avg_flow_lbm_s", "rms_front_accel_g"})
    EXPECT_GT(noisy.Get(metric), quiet.Get(metric)) << metric;
  // More saturation, a lower equivalent gain: the force tracks less.
  EXPECT_LT(noisy.Get("valve_equivalent_gain"), quiet.Get("valve_equivalent_gain"));
}

}  // namespace
}  // namespace railopt::vehicle::sensor_noise_test
