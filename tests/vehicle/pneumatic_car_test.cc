// The 15-DOF car with linearized pneumatic actuators (vehicle/pneumatic_car.h).
#include <railopt/vehicle/pneumatic_car.h>

#include <cmath>
#include <string>

#include <railopt/core/error.h>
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
  return ps;
}

// The design of the thesis car with the valve's bandwidth (Hz; 0: instantaneous).
VehicleDesign ThesisDesign(const Model& model, double bandwidth_hz) {
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("valve.bandwidth_hz", bandwidth_hz, kHere);
  return DesignFromParameters(ps);
}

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
  for (double bandwidth : {0.0, 20.0}) {
    const VehicleDesign d = ThesisDesign(model, bandwidth);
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

TEST(PneumaticCarTest, AnotherValveGainFromTheRecordedSweepEqualsAFreshDecomposition) {
  // The N = 1 decomposition with the injected responses gives the loop at any
  // N by a 2x2 solve per frequency (ResponseSweep); a new decomposition at N
  // must agree (the instantaneous valve's area rows excepted: N cmd).
  VehicleModel model;
  for (double bandwidth : {0.0, 20.0}) {
    const VehicleDesign d = ThesisDesign(model, bandwidth);
    const pneumatic::LinearActuator& actuator = *d.pneumatic;
    const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
    const std::vector<double> f = d.grid.Build();
    const ModalResponse at_one(m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, 1.0)));
    ResponseSweep sweep;
    at_one.Record(d.MakeTrack(), f, &sweep);
    at_one.RecordInjections(&sweep);
    for (double n : {0.6, 0.1}) {
      const ModalResponse at_n(m, BuildClosedLoop(m, d.Gains(m), VehicleActuatorOf(actuator, n)));
      ASSERT_TRUE(at_n.ok());
      OutputPsds fresh, formed;
      at_n.Compute(d.MakeTrack(), f, &fresh);
      at_one.FormPsds(sweep, n - 1.0, &formed);
      for (int o = 0; o < kNumOutputs; ++o)
        EXPECT_NEAR(
            MeanSquareLogTrapezoid(f, formed.psd[o]) / MeanSquareLogTrapezoid(f, fresh.psd[o]), 1.0,
            1e-7)
            << OutputName(static_cast<Output>(o)) << " N " << n;
      // Behind a spool lag the area is a state of its own: its rows too.
      std::vector<int> valve = {kFrontValveCommand, kRearValveCommand};
      if (bandwidth > 0.0) valve.insert(valve.end(), {kFrontValveArea, kRearValveArea});
      for (int e : valve)
        EXPECT_NEAR(MeanSquareLogTrapezoid(f, formed.valve_psd[e]) /
                        MeanSquareLogTrapezoid(f, fresh.valve_psd[e]),
                    1.0, 1e-7)
            << "valve output " << e << " N " << n;
      const std::array<double, 2> ms = ValveCommandMeanSquares(sweep, n - 1.0);
      // The small-gain bound holds: ||T(jw)||_2 <= InjectionGainBound() on the grid.
      if (n == 0.6) {
        double peak = 0.0;
        for (const auto& inj : sweep.transfer) {
          Eigen::Matrix2cd t;
          t << inj[0][0], inj[1][0], inj[0][1], inj[1][1];
          peak = std::max(peak, Eigen::JacobiSVD<Eigen::Matrix2cd>(t).singularValues()(0));
        }
        EXPECT_GT(peak, 0.0);
        EXPECT_LE(peak, at_one.InjectionGainBound());
      }
      EXPECT_NEAR(ms[0] / MeanSquareLogTrapezoid(f, fresh.valve_psd[kFrontValveCommand]), 1.0,
                  1e-7);
    }
  }
}

TEST(PneumaticCarTest, TheSmallGainCertificateNeverPassesAnUnstableLoop) {
  // Wherever |N - 1| InjectionGainBound() < 1 the loop at N must be stable by
  // its own eigenvalues; designs from the joint study's box, the lightly damped
  // slow-spool loops included, at the largest gain change the bound allows.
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
    const double bound = at_one.InjectionGainBound();
    ASSERT_GT(bound, 0.0);
    // The largest certified change (every N in (0, 1] when the bound is below 1).
    const double n = std::max(1e-3, 1.0 - 0.999 / bound);
    EXPECT_LT(SpectralAbscissa(StateMatrix(m, d.Gains(m), VehicleActuatorOf(actuator, n))), 0.0)
        << "design cv " << x[0] << " kf " << x[2] << " bandwidth " << x[3] << " N " << n;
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
  EXPECT_LT(sol.valve_gain, 0.9);
  EXPECT_GT(sol.valve[0].saturation_fraction, 0.05);
  const double sigma = std::max(sol.rms_command_in2[0], sol.rms_command_in2[1]);
  EXPECT_NEAR(sol.valve_gain, std::erf(0.02 / (std::sqrt(2.0) * sigma)), 2e-4);
  // Small signal: the gain stays 1 and the same valve reads unsaturated.
  ps.Set("solver.equivalent_linearization", false, kHere);
  const Metrics small = Evaluate(model, ps);
  EXPECT_EQ(small.Get("valve_equivalent_gain"), 1.0);
  EXPECT_EQ(small.Get("equivalent_linearization_iterations"), 1.0);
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
  const double q_air = Evaluate(model, airspring).Get("avg_flow_lbm_s");
  const double q_cyl = Evaluate(model, cylinder).Get("avg_flow_lbm_s");
  EXPECT_LT(q_cyl, 0.6 * q_air);  // section 5.5: about 65 % less
}

TEST(PneumaticCarTest, IdealAndLagActuatorsReportNoFlow) {
  VehicleModel model;
  ParameterSet ps = ThesisPneumaticCar(model);
  ps.Set("actuator.dynamics", std::string("lag1"), kHere);
  ps.Set("actuator.bandwidth_hz", 3.0, kHere);
  const Metrics m = Evaluate(model, ps);
  EXPECT_EQ(m.Get("avg_flow_lbm_s"), 0.0);
  EXPECT_EQ(m.Get("compressor_power_hp"), 0.0);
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
