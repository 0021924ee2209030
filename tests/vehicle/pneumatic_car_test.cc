// The 15-DOF car with linearized pneumatic actuators (vehicle/pneumatic_car.h).
#include <railopt/vehicle/pneumatic_car.h>

#include <cmath>
#include <string>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/pneumatic/flow_statistics.h>
#include <railopt/pneumatic/linear_actuator_keys.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/modal_response.h>
#include <railopt/vehicle/vehicle_model.h>

#include <gtest/gtest.h>
#include "test_constants.h"

namespace railopt::vehicle {
namespace {

// The thesis design on the car: local control with Table 3.4.2's gains,
// Table 4.5.1's airspring, 0.14 in^2 valves, k_f = 0.003 in^2/lb, 130 psig.
ParameterSet ThesisPneumaticCar(const Model& model) {
  ParameterSet ps(&model.schema());
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string("pneumatic"), kHere);
  ps.Set("actuator.kf", 0.003, kHere);
  ps.Set("valve.max_area", 0.14, kHere);
  ps.Set("solver.compute_critical_speed", false, kHere);
  ps.Set("actuator.line_volume_in3", 0.0, kHere);  // the thesis actuator: no passage
  return ps;
}

// The design of the thesis car with the valve's bandwidth (Hz; 0:
// instantaneous), and with `sensor_chain` the joint study's anti-alias
// filter, sampling and delay in front of the actuators.
VehicleDesign ThesisDesign(const Model& model, double bandwidth_hz, bool sensor_chain = false) {
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("valve.bandwidth_hz", bandwidth_hz, kHere);
  if (sensor_chain) {
    ps.Set("sensor.filter_hz", 100.0, kHere);
    ps.Set("control.sample_hz", 500.0, kHere);
    ps.Set("control.delay_ms", 1.0, kHere);
  }
  return DesignFromParameters(ps);
}

// Valve bandwidths (Hz) and sensor chains the loop's identities are checked on.
struct LoopCase {
  double bandwidth_hz;
  bool sensor_chain;
};
constexpr LoopCase kLoopCases[] = {{0.0, false}, {20.0, false}, {0.0, true}, {20.0, true}};

Metrics Evaluate(const Model& model, const ParameterSet& ps) {
  model.Validate(ps);
  const Evaluation ev = model.Evaluate(ps, EvaluationOptions{});
  EXPECT_TRUE(ev.ok()) << ev.reason;
  return ev.metrics;
}

TEST(PneumaticCarTest, TendsToTheIdealActuatorAsTheLoopBecomesFastAndUnsaturated) {
  VehicleModel model;
  ParameterSet ideal = ThesisPneumaticCar(model);
  ideal.Set("actuator.dynamics", std::string("ideal"), kHere);
  ParameterSet fast = ThesisPneumaticCar(model);
  fast.Set("actuator.kf", 3.0, kHere);  // 1000 x the thesis gain: loop pole ~2e5 Hz
  fast.Set("valve.max_area", 1000.0, kHere);
  fast.Set("valve.bandwidth_hz", 1.0e6, kHere);
  fast.Set("actuator.dead_volume", 0.0, kHere);
  const Metrics a = Evaluate(model, ideal), b = Evaluate(model, fast);
  for (const char* name :
       {"rms_front_accel_g", "rms_rear_accel_g", "rms_cg_accel_g", "rms_front_stroke_in",
        "rms_rear_stroke_in", "rms_front_actuator_force_lb", "rms_rear_actuator_force_lb"}) {
    EXPECT_NEAR(b.Get(name) / a.Get(name), 1.0, 0.01) << name;
  }
  EXPECT_GT(b.Get("valve_equivalent_gain"), 0.999);
}

TEST(PneumaticCarTest, ModalResponseEqualsTheStateSpaceSolve) {
  VehicleModel model;
  for (const LoopCase& lc : kLoopCases) {
    SCOPED_TRACE(testing::Message() << lc.bandwidth_hz << " Hz valve, chain " << lc.sensor_chain);
    const VehicleDesign d = ThesisDesign(model, lc.bandwidth_hz, lc.sensor_chain);
    const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    const ClosedLoop cl = BuildClosedLoop(m, d.Gains(m), d.actuator);
    const std::vector<double> f = d.grid.Build();
    OutputPsds modal, direct;
    const ModalResponse mr(m, cl);
    ASSERT_TRUE(mr.ok());
    mr.Compute(d.MakeTrack(), f, &modal);
    ComputeOutputPsdsOfClosedLoop(m, cl, d.MakeTrack(), f, &direct);
    for (int o = 0; o < kNumOutputs; ++o) {
      const double ms_m = MeanSquareLogTrapezoid(f, modal.psd[o]);
      const double ms_d = MeanSquareLogTrapezoid(f, direct.psd[o]);
      EXPECT_NEAR(ms_m / ms_d, 1.0, 1e-8) << OutputName(static_cast<Output>(o));
    }
    for (int e = 0; e < kNumValveOutputs; ++e) {
      const double ms_m = MeanSquareLogTrapezoid(f, modal.valve_psd[e]);
      const double ms_d = MeanSquareLogTrapezoid(f, direct.valve_psd[e]);
      EXPECT_GT(ms_d, 0.0);
      EXPECT_NEAR(ms_m / ms_d, 1.0, 1e-8) << "valve output " << e;
    }
  }
}

// Gains away from the small-signal point: the valve gain, a lower mean
// pressure, a lower flow gain and a leak (the thesis design's averages).
pneumatic::ActuatorGains Moved(const pneumatic::LinearActuator& actuator, double n) {
  pneumatic::ActuatorGains g = actuator.SmallSignalGains();
  g.valve_gain = n;
  g.pressure = 107.0;
  g.flow_gain *= 0.86;
  g.leak = -0.001;
  return g;
}

Injection Both(const pneumatic::LinearActuator& actuator, const pneumatic::ActuatorGains& g) {
  Injection inj;
  inj.truck = {actuator.InjectionAt(g), actuator.InjectionAt(g)};
  return inj;
}

TEST(PneumaticCarTest, AnInjectionIntoTheRecordedSweepEqualsAFreshDecomposition) {
  // The small-signal decomposition with the injected responses gives the loop
  // at any gains by a 2x2 solve per frequency (ResponseSweep); a decomposition
  // at those gains must agree (the recorded areas are the unit-gain ones: N a).
  VehicleModel model;
  for (const LoopCase& lc : kLoopCases) {
    SCOPED_TRACE(testing::Message() << lc.bandwidth_hz << " Hz valve, chain " << lc.sensor_chain);
    const VehicleDesign d = ThesisDesign(model, lc.bandwidth_hz, lc.sensor_chain);
    const pneumatic::LinearActuator& actuator = *d.pneumatic;
    const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    const std::vector<double> f = d.grid.Build();
    const ModalResponse at_one(
        m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, 1.0, d.CommandFilter())));
    ResponseSweep sweep;
    at_one.Record(d.MakeTrack(), f, &sweep);
    at_one.RecordInjections(&sweep);
    for (const pneumatic::ActuatorGains& g :
         {actuator.WithValveGain(0.6), Moved(actuator, 0.6), Moved(actuator, 0.1)}) {
      const ModalResponse fresh_loop(
          m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, g, d.CommandFilter())));
      ASSERT_TRUE(fresh_loop.ok());
      OutputPsds fresh, formed;
      fresh_loop.Compute(d.MakeTrack(), f, &fresh);
      const Injection inj = Both(actuator, g);
      at_one.FormPsds(sweep, inj, &formed);
      const std::string at = "N " + std::to_string(g.valve_gain) + " P_m " +
                             std::to_string(g.pressure) + " bandwidth " +
                             std::to_string(lc.bandwidth_hz);
      for (int o = 0; o < kNumOutputs; ++o)
        EXPECT_NEAR(
            MeanSquareLogTrapezoid(f, formed.psd[o]) / MeanSquareLogTrapezoid(f, fresh.psd[o]), 1.0,
            1e-7)
            << OutputName(static_cast<Output>(o)) << " " << at;
      for (int e = 0; e < kNumValveOutputs; ++e) {
        const double scale = e >= kFrontValveArea ? g.valve_gain * g.valve_gain : 1.0;
        EXPECT_NEAR(scale * MeanSquareLogTrapezoid(f, formed.valve_psd[e]) /
                        MeanSquareLogTrapezoid(f, fresh.valve_psd[e]),
                    1.0, 1e-7)
            << "valve output " << e << " " << at;
      }
      // The rows' moments: the command's mean square as the fresh loop's PSD.
      const std::array<TruckMoments, 2> ms = RowMoments(sweep, inj);
      EXPECT_NEAR(ms[0].command / MeanSquareLogTrapezoid(f, fresh.valve_psd[kFrontValveCommand]),
                  1.0, 1e-7)
          << at;
      EXPECT_NEAR(ms[1].area * g.valve_gain * g.valve_gain /
                      MeanSquareLogTrapezoid(f, fresh.valve_psd[kRearValveArea]),
                  1.0, 1e-7)
          << at;
      // The small-gain bound holds: ||T(jw)||_2 <= InjectionGainBound() on the grid,
      // and the loop under the injection has the fresh loop's abscissa.
      double peak = 0.0;
      for (size_t i = 0; i < f.size(); ++i) {
        const double w = 2.0 * units::kPi * f[i];
        Eigen::Matrix2cd t;
        for (int k = 0; k < 2; ++k)
          for (int j = 0; j < 2; ++j) {
            const auto& row = sweep.transfer[i][static_cast<size_t>(j)][static_cast<size_t>(k)];
            const pneumatic::PressureInjection& c = inj.truck[static_cast<size_t>(k)];
            t(k, j) = c.alpha * row[kAreaRow] + c.lambda * row[kPressureRow] +
                      std::complex<double>(c.nu, w * c.mu) * row[kStrokeRow];
          }
        peak = std::max(peak, Eigen::JacobiSVD<Eigen::Matrix2cd>(t).singularValues()(0));
      }
      EXPECT_GT(peak, 0.0);
      EXPECT_LE(peak, at_one.InjectionGainBound(inj)) << at;
      EXPECT_NEAR(at_one.SpectralAbscissaUnder(inj), fresh_loop.spectral_abscissa(),
                  1e-6 * std::abs(fresh_loop.spectral_abscissa()))
          << at;
    }
  }
}

TEST(PneumaticCarTest, TheSmallGainCertificateNeverPassesAnUnstableLoop) {
  // Wherever InjectionGainBound() < 1 the loop under the injection must be
  // stable by its own eigenvalues; designs from the joint study's box, the
  // lightly damped slow-spool loops included, at the largest change of the
  // valve gain the bound allows, and at the moved flows and pressure.
  VehicleModel model;
  const double designs[][5] = {// cv, ca, kf, bandwidth, dead volume
                               {9000, 400, 3e-3, 0, 0},     {9000, 400, 3e-4, 20, 0},
                               {2777, 196, 5.4e-4, 90, 1},  {6493, 775, 7.4e-5, 2.2, 1},
                               {30000, 3000, 3e-2, 2, 150}, {500, 2000, 1e-2, 5, 50}};
  for (const auto& x : designs) {
    ParameterSet ps = ThesisPneumaticCar(model);
    ps.Set("control.cv", x[0], kHere);
    ps.Set("control.ca", x[1], kHere);
    ps.Set("actuator.kf", x[2], kHere);
    ps.Set("valve.bandwidth_hz", x[3], kHere);
    ps.Set("actuator.dead_volume", x[4], kHere);
    const VehicleDesign d = DesignFromParameters(ps);
    const pneumatic::LinearActuator& actuator = *d.pneumatic;
    const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    const ModalResponse at_one(m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, 1.0)));
    ASSERT_LT(at_one.spectral_abscissa(), 0.0);
    const double bound =
        at_one.InjectionGainBound(Both(actuator, actuator.WithValveGain(0.0 + 1e-9)));
    ASSERT_GT(bound, 0.0);
    // The largest certified valve-gain change (every N in (0, 1] when the bound is below 1).
    const double n = std::max(1e-3, 1.0 - 0.999 / bound);
    for (const pneumatic::ActuatorGains& g : {actuator.WithValveGain(n), Moved(actuator, 1.0)}) {
      if (!(at_one.InjectionGainBound(Both(actuator, g)) < 1.0)) continue;
      EXPECT_LT(SpectralAbscissa(StateMatrix(m, d.Gains(m), VehicleActuatorOf(actuator, g))), 0.0)
          << "design cv " << x[0] << " kf " << x[2] << " bandwidth " << x[3] << " N "
          << g.valve_gain << " P_m " << g.pressure;
    }
  }
}

TEST(PneumaticCarTest, PassiveImpedanceActsWithoutControl) {
  // The airspring with its force loop is there on a passive car: with a slow
  // loop (k_f = 8e-5, section 4.5b's ~1000 lb-s/ft) its damping changes the ride.
  VehicleModel model;
  ParameterSet pn = ThesisPneumaticCar(model);
  pn.Set("control.law", std::string("passive"), kHere);
  pn.Set("actuator.kf", 8e-5, kHere);
  ParameterSet bare = pn;
  bare.Set("actuator.dynamics", std::string("ideal"), kHere);
  const Metrics a = Evaluate(model, bare), b = Evaluate(model, pn);
  EXPECT_GT(std::abs(b.Get("rms_front_stroke_in") / a.Get("rms_front_stroke_in") - 1.0), 0.02);
  EXPECT_GT(b.Get("actuator_stroke_damping_lb_s_ft"), 500.0);
}

TEST(PneumaticCarTest, EquivalentGainAgreesWithTheRmsCommandItProduces) {
  VehicleModel model;
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("valve.max_area", 0.02, kHere);  // a valve that saturates often
  const VehicleDesign d = DesignFromParameters(ps);
  const pneumatic::LinearActuator& actuator = *d.pneumatic;
  VehicleSpectra s;
  double abscissa = 0.0;
  const std::vector<double> f = d.grid.Build();
  const PneumaticCarSolution sol =
      SolvePneumaticCar(d, actuator, d.pneumatic_linearization, f, &s, &abscissa);
  ASSERT_EQ(sol.status, EvaluationStatus::kOk) << sol.reason;
  EXPECT_LT(sol.valve_gain(), 0.9);
  for (const TruckLinearization& t : sol.truck) {
    EXPECT_GT(t.valve.saturation_fraction, 0.05);
    // Each truck's gain is erf of its own rms command (to the solver's tolerance).
    EXPECT_NEAR(t.gains.valve_gain, std::erf(0.02 / (std::sqrt(2.0) * t.rms_command_in2)), 2e-4);
  }
  // Small signal: the gain stays 1 and the same valve reads unsaturated.
  ps.Set("solver.equivalent_linearization", false, kHere);
  ps.Set("solver.statistical_pressures", false, kHere);
  const Metrics small = Evaluate(model, ps);
  EXPECT_EQ(small.Get("valve_equivalent_gain"), 1.0);
  EXPECT_EQ(small.Get("equivalent_linearization_iterations"), 1.0);
}

TEST(PneumaticCarTest, StatisticalPressuresAgreeWithTheStatisticsTheyProduce) {
  // At the solution each truck's mean pressure, flow gain and leak are those
  // of flow_statistics.h at the rms pressure difference and correlation the
  // car gives; large excursions put the mean pressure below the small-signal
  // point, as the nonlinear car's does.
  VehicleModel model;
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("actuator.kf", 9.65e-5, kHere);
  ps.Set("valve.max_area", 0.4, kHere);
  ps.Set("valve.bandwidth_hz", 15.0, kHere);
  ps.Set("control.cv", 6716.0, kHere);
  ps.Set("control.ca", 953.0, kHere);
  const VehicleDesign d = DesignFromParameters(ps);
  const pneumatic::LinearActuator& actuator = *d.pneumatic;
  VehicleSpectra s;
  double abscissa = 0.0;
  const PneumaticCarSolution sol =
      SolvePneumaticCar(d, actuator, d.pneumatic_linearization, d.grid.Build(), &s, &abscissa);
  ASSERT_EQ(sol.status, EvaluationStatus::kOk) << sol.reason;
  const pneumatic::LinearActuatorOptions& o = actuator.options();
  const pneumatic::ServoValve valve(o.valve, o.supply, o.gas, pneumatic::Failure::kNone);
  for (const TruckLinearization& t : sol.truck) {
    const pneumatic::ChamberFlowStatistics st = pneumatic::GaussianChamberFlows(
        valve, o.supply, {t.rms_pressure_difference_psi, t.area_pressure_correlation}, 110.0);
    // The solver's tolerance is 1e-4 relative on the scaled gains.
    EXPECT_NEAR(t.gains.pressure, st.mean_pressure, 2e-4 * actuator.operating_point().pressure);
    EXPECT_NEAR(t.gains.flow_gain, st.flow_gain, 2e-4 * actuator.operating_point().flow_gain());
    EXPECT_LT(t.gains.pressure, actuator.operating_point().pressure - 5.0);
    EXPECT_LT(t.gains.leak, 0.0);
  }
}

TEST(PneumaticCarTest, RideApproachesIdealAsTheForceLoopGainRises) {
  // Table 4.5.4's trend: rms acceleration falls toward the ideal actuator's as k_f rises.
  VehicleModel model;
  ParameterSet ideal = ThesisPneumaticCar(model);
  ideal.Set("actuator.dynamics", std::string("ideal"), kHere);
  const double a_ideal = Evaluate(model, ideal).Get("rms_front_accel_g");
  double previous = 1e300;
  for (double kf : {3e-5, 3e-4, 3e-3}) {
    ParameterSet ps = ThesisPneumaticCar(model);
    ps.Set("actuator.kf", kf, kHere);
    ps.Set("valve.max_area", 1.0, kHere);  // Table 4.5.4's unsaturated valve
    const double gap = Evaluate(model, ps).Get("rms_front_accel_g") - a_ideal;
    EXPECT_LT(std::abs(gap), previous) << "kf " << kf;
    previous = std::abs(gap);
  }
}

TEST(PneumaticCarTest, MeanFlowRisesWithChamberVolumeAndACylinderCutsIt) {
  VehicleModel model;
  double previous = 0.0;
  for (double dead : {0.0, 50.0, 150.0}) {
    ParameterSet ps = ThesisPneumaticCar(model);
    ps.Set("actuator.dead_volume", dead, kHere);
    const double flow = Evaluate(model, ps).Get("avg_flow_lbm_s");
    EXPECT_GT(flow, previous) << "dead volume " << dead;
    previous = flow;
  }
  ParameterSet airspring = ThesisPneumaticCar(model);
  ParameterSet cylinder = airspring;
  cylinder.Set("actuator.kind", std::string("cylinder"), kHere);
  cylinder.Set("actuator.cylinder_area", 25.0, kHere);
  cylinder.Set("actuator.dead_volume", 2.5, kHere);
  // Section 5.5's 1.5 in travel, without the check that it reaches past the
  // bump stops' compression (no stops).
  cylinder.Set("bumpstop.stiffness", 0.0, kHere);
  const double q_air = Evaluate(model, airspring).Get("avg_flow_lbm_s");
  const double q_cyl = Evaluate(model, cylinder).Get("avg_flow_lbm_s");
  EXPECT_LT(q_cyl, 0.6 * q_air);  // section 5.5: about 65 % less
}

TEST(PneumaticCarTest, IdealAndLagActuatorsLeaveTheFlowAbsent) {
  VehicleModel model;
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("actuator.dynamics", std::string("lag1"), kHere);
  ps.Set("actuator.bandwidth_hz", 3.0, kHere);
  const Metrics m = Evaluate(model, ps);
  EXPECT_TRUE(Metrics::IsAbsent(m.Get("avg_flow_lbm_s")));
  EXPECT_TRUE(Metrics::IsAbsent(m.Get("compressor_power_hp")));
  EXPECT_NEAR(m.Get("actuator_bandwidth_hz"), 3.0, 1e-6);
}

TEST(PneumaticCarTest, BadPneumaticInputNamesTheKey) {
  VehicleModel model;
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("valve.kind", std::string("bang-bang"), kHere);
  try {
    model.Validate(ps);
    FAIL() << "a bang-bang valve was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("valve.kind"), std::string::npos) << e.what();
  }
  ParameterSet ps2 = ThesisPneumaticCar(model);
  EXPECT_THROW(ps2.Set("valve.bandwidth_hz", -1.0, kHere), UserError);
  EXPECT_THROW(ps2.Set("actuator.dead_volume", -1.0, kHere), UserError);
  EXPECT_THROW(ps2.Set("solver.equivalent_linearization_tolerance", 0.5, kHere), UserError);
}

TEST(PneumaticCarTest, AnUnstableLinearizationIsAFailedCaseWithItsReason) {
  // A negative velocity gain (sky-hook anti-damping) through the actuator:
  // the small-signal loop is unstable, and the evaluation says so.
  VehicleModel model;
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("control.cv", -9000.0, kHere);
  model.Validate(ps);
  const Evaluation ev = model.Evaluate(ps, EvaluationOptions{});
  ASSERT_FALSE(ev.ok());
  EXPECT_EQ(ev.status, EvaluationStatus::kUnstable);
  EXPECT_NE(ev.reason.find("unstable"), std::string::npos) << ev.reason;
}

}  // namespace
}  // namespace railopt::vehicle

namespace railopt::vehicle {
namespace {

TEST(PneumaticCarTest, TheValveLoopWithTheCarTendsToTheHeldStrokeLoopAtHighFrequency) {
  // Far above the car's modes the stroke barely moves under the actuator's
  // force, so without the ride controller the loop broken at the valve is
  // the stroke-held one (LinearActuator::ValveLoopGain, itself checked
  // against the realized actuator's f0 / f_i = L / (1 + L)); near the modes
  // the car changes it. (With the local law the carbody accelerometer adds
  // a path that stays at high frequency: C_a / m per unit force.)
  VehicleModel model;
  for (double bandwidth : {0.0, 20.0}) {
    ParameterSet ps = ThesisPneumaticCar(model);
    ps.Set("valve.bandwidth_hz", bandwidth, kHere);
    ps.Set("control.law", std::string("passive"), kHere);
    const VehicleDesign d = DesignFromParameters(ps);
    const pneumatic::LinearActuator& actuator = *d.pneumatic;
    const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    const ModalResponse at_one(m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, 1.0)));
    ResponseSweep sweep;
    at_one.Record(d.MakeTrack(), d.grid.Build(), &sweep);
    at_one.RecordInjections(&sweep);
    const pneumatic::ActuatorGains g = Moved(actuator, 0.6);
    const auto loop = ValveLoopGains(sweep, Both(actuator, g));
    double low_difference = 0.0;
    for (size_t i = 0; i < sweep.frequency_hz.size(); ++i) {
      const double w = units::kTwoPi * sweep.frequency_hz[i];
      const std::complex<double> held = actuator.ValveLoopGain(w, g);
      const std::complex<double> t = VehicleActuatorOf(actuator, g).Laplace({0.0, w});
      EXPECT_NEAR(std::abs(held / (t / (1.0 - t)) - 1.0), 0.0, 1e-9);
      if (sweep.frequency_hz[i] > 50.0) {
        EXPECT_NEAR(std::abs(loop[0][i] / held - 1.0), 0.0, 0.02) << sweep.frequency_hz[i];
      } else {
        low_difference = std::max(low_difference, std::abs(loop[0][i] / held - 1.0));
      }
    }
    EXPECT_GT(low_difference, 0.1);  // the car is there
  }
}

}  // namespace
}  // namespace railopt::vehicle
