#include <railopt/vehicle/modes_model.h>
#include <railopt/vehicle/vehicle_model.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>

#include <railopt/track/track_psd.h>

#include <gtest/gtest.h>
#include "test_constants.h"

namespace railopt::vehicle {
namespace {

ParameterSet Defaults(const Model& model) { return ParameterSet(&model.schema()); }

TEST(VehicleModelTest, SchemaHasEveryTableParameterBySymbol) {
  VehicleModel model;
  for (const char* key : {"vehicle.ksy",
                          "vehicle.csy",
                          "vehicle.kpy",
                          "vehicle.mc",
                          "vehicle.conicity",
                          "vehicle.a11",
                          "vehicle.delta0",
                          "vehicle.f33",
                          "vehicle.f11",
                          "vehicle.f12",
                          "vehicle.f22",
                          "vehicle.kz",
                          "vehicle.csz",
                          "vehicle.kspsi",
                          "vehicle.cspsi",
                          "vehicle.hcs",
                          "vehicle.hts",
                          "vehicle.htp",
                          "vehicle.ls",
                          "vehicle.b",
                          "vehicle.dp",
                          "vehicle.ds",
                          "vehicle.icz",
                          "vehicle.icx",
                          "vehicle.itz",
                          "vehicle.mt",
                          "vehicle.mw",
                          "vehicle.iwz",
                          "vehicle.iwy",
                          "vehicle.r0",
                          "vehicle.a",
                          "vehicle.n",
                          "vehicle.w",
                          "operation.speed_mph",
                          "track.class",
                          "track.scale",
                          "control.law",
                          "control.cv",
                          "control.ca",
                          "actuator.dynamics",
                          "actuator.bandwidth_hz",
                          "actuator.damping_ratio",
                          "solver.f_min_hz"})
    EXPECT_NE(model.schema().Find(key), nullptr) << key;
  EXPECT_EQ(model.schema().Find("vehicle.ksy")->unit, "lb/ft");
}

TEST(VehicleModelTest, MetricsMatchDeclaredNamesAndAreFinite) {
  VehicleModel model;
  ParameterSet ps = Defaults(model);
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string("lag1"), kHere);
  ps.Set("actuator.bandwidth_hz", 3.0, kHere);
  EvaluationOptions opt;
  opt.record_tables = true;
  const Evaluation ev = model.Evaluate(ps, opt);
  ASSERT_TRUE(ev.ok()) << ev.reason;
  const std::vector<std::string> names = model.metric_names();
  ASSERT_EQ(ev.metrics.items().size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(ev.metrics.name(i), names[i]);
  // Reported in the declared order, so no name was copied.
  EXPECT_TRUE(ev.metrics.shares_names());
  std::string bad;
  EXPECT_TRUE(ev.metrics.AllFinite(&bad)) << bad;
  ASSERT_EQ(ev.tables.size(), 2u);
  EXPECT_EQ(ev.tables[0].columns[0], "frequency_hz");
  EXPECT_EQ(ev.tables[0].columns[1], "front_accel_g2_hz");
  EXPECT_GT(ev.tables[0].rows(), 100u);
  EXPECT_GT(ev.metrics.Get("rms_front_actuator_force_lb"), 0.0);
  EXPECT_GT(ev.metrics.Get("avg_power_kw"), 0.0);
}

TEST(VehicleModelTest, UnstableDesignIsAStatusNotACrash) {
  VehicleModel model;
  ParameterSet ps = Defaults(model);
  ps.Set("operation.speed_mph", 260.0, kHere);  // above the 194 mph critical speed
  const Evaluation ev = model.Evaluate(ps, {});
  EXPECT_EQ(ev.status, EvaluationStatus::kUnstable);
  EXPECT_NE(ev.reason.find("unstable"), std::string::npos) << ev.reason;
}

TEST(VehicleModelTest, RoughnessScaleScalesMeanSquares) {
  VehicleModel model;
  ParameterSet a = Defaults(model), b = Defaults(model);
  a.Set("solver.compute_critical_speed", false, kHere);
  b.Set("solver.compute_critical_speed", false, kHere);
  b.Set("track.scale", 4.0, kHere);
  const Evaluation ea = model.Evaluate(a, {}), eb = model.Evaluate(b, {});
  ASSERT_TRUE(ea.ok() && eb.ok());
  // Linear model: rms scales with sqrt(scale) exactly.
  EXPECT_NEAR(eb.metrics.Get("rms_front_accel_g") / ea.metrics.Get("rms_front_accel_g"), 2.0,
              1e-12);
  EXPECT_NEAR(eb.metrics.Get("rms_rear_stroke_in") / ea.metrics.Get("rms_rear_stroke_in"), 2.0,
              1e-12);
}

TEST(VehicleModelTest, ValidateRejectsInvertedGrid) {
  VehicleModel model;
  ParameterSet ps = Defaults(model);
  ps.Set("solver.f_min_hz", 50.0, kHere);
  ps.Set("solver.f_max_hz", 10.0, kHere);
  EXPECT_THROW(model.Validate(ps), UserError);
}

TEST(VehicleModelTest, ConjugatedLagNeedsALagAndTakesTheDirectSolve) {
  // model.conjugated_lag conjugates the actuator response: rejected where
  // there is no lag to conjugate; accepted with lag1, whose metrics then differ
  // from the causal lag's (a lead lowers the front acceleration here).
  VehicleModel model;
  ParameterSet ps = Defaults(model);
  ps.Set("model.conjugated_lag", true, kHere);
  EXPECT_THROW(model.Validate(ps), UserError);  // actuator.dynamics = ideal
  ps.Set("control.law", std::string("local"), kHere);
  ps.Set("actuator.dynamics", std::string("lag1"), kHere);
  ps.Set("actuator.bandwidth_hz", 5.0, kHere);
  ps.Set("solver.compute_critical_speed", false, kHere);
  EXPECT_NO_THROW(model.Validate(ps));
  const Evaluation lead = model.Evaluate(ps, {});
  ps.Set("model.conjugated_lag", false, kHere);
  const Evaluation lag = model.Evaluate(ps, {});
  ASSERT_TRUE(lead.ok() && lag.ok()) << lead.reason;
  EXPECT_LT(lead.metrics.Get("rms_front_accel_g"), lag.metrics.Get("rms_front_accel_g"));
}

TEST(VehicleModelTest, CriticalSpeedRangeIsWhatValidateAccepts) {
  // The search starts at 10 mph: the schema's range says so, so that every
  // in-range end is accepted by Validate and none below it reaches it.
  VehicleModel model;
  ParameterSet ps = Defaults(model);
  EXPECT_THROW(ps.Set("solver.critical_v_max_mph", 10.0, kHere), UserError);
  EXPECT_THROW(ps.Set("solver.critical_v_max_mph", 5.0, kHere), UserError);
  ps.Set("solver.critical_v_max_mph", 10.5, kHere);
  EXPECT_NO_THROW(model.Validate(ps));
}

TEST(VehicleModelTest, EigenvaluesNotComputedAreNoInstabilityVerdict) {
  // FastSpectralAbscissa returns infinity when both eigensolvers fail (a
  // state matrix out of floating-point scale): a non-finite failure, not
  // "unstable with eigenvalue real part inf".
  VehicleDesign d;
  const VehicleSpectra none = UnstableSpectra(d, std::numeric_limits<double>::infinity());
  EXPECT_EQ(none.status, EvaluationStatus::kNonFinite);
  EXPECT_NE(none.reason.find("could not be computed"), std::string::npos) << none.reason;
  const VehicleSpectra nan = UnstableSpectra(d, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(nan.status, EvaluationStatus::kNonFinite);
  const VehicleSpectra unstable = UnstableSpectra(d, 0.5);
  EXPECT_EQ(unstable.status, EvaluationStatus::kUnstable);
  EXPECT_NE(unstable.reason.find("unstable"), std::string::npos) << unstable.reason;
}

TEST(VehicleModelTest, DirectSpectraApiOnACallerGrid) {
  VehicleDesign d;
  const std::vector<double> f = {0.5, 1.0, 2.0};
  const VehicleSpectra s = ComputeVehicleSpectra(d, f);
  ASSERT_EQ(s.status, EvaluationStatus::kOk);
  ASSERT_EQ(s.front_accel_g.size(), 3u);
  EXPECT_GT(s.front_accel_g[1], 0.0);
  EXPECT_GT(s.rear_stroke_in[1], 0.0);
  d.speed_in_per_s = 300 * 17.6;
  EXPECT_EQ(ComputeVehicleSpectra(d, f).status, EvaluationStatus::kUnstable);
}

std::string TempFile(const std::string& name) {
  return ::testing::TempDir() + "/railopt_vehicle_" + name;
}

TEST(VehicleModelTest, MeasuredTrackFileKey) {
  // The class 6 analytic PSDs tabulated at 40 points per decade over
  // 1e-4..10 rad/ft: the measured-track path must give the analytic metrics
  // to the log-log interpolation error (0.5 %).
  const std::string path = TempFile("track.csv");
  {
    const track::AnalyticTrackParameters c6 = track::FraClass(6);
    std::ofstream out(path);
    out << "# class 6 sampled\nwavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,"
           "crosslevel_in2_per_rad_per_ft\n";
    for (int i = 0; i <= 200; ++i) {
      const double omega_ft = 1e-4 * std::pow(10.0, 5.0 * i / 200.0);
      const double omega_in = omega_ft / 12.0;
      // in^2/(rad/in) -> in^2/(rad/ft): divide by 12.
      out << omega_ft << "," << track::AlignmentPsd(c6, omega_in) / 12.0 << ","
          << track::CrosslevelPsd(c6, omega_in) / 12.0 << "\n";
    }
  }
  VehicleModel model;
  ParameterSet a = Defaults(model), b = Defaults(model);
  a.Set("solver.compute_critical_speed", false, kHere);
  b.Set("solver.compute_critical_speed", false, kHere);
  b.Set("track.kind", std::string("measured"), kHere);
  b.Set("track.file", path, kHere);
  model.Validate(b);
  const Evaluation ea = model.Evaluate(a, {}), eb = model.Evaluate(b, {});
  ASSERT_TRUE(ea.ok() && eb.ok()) << eb.reason;
  for (const char* m : {"rms_front_accel_g", "rms_rear_stroke_in", "rms_cg_accel_g"})
    EXPECT_NEAR(eb.metrics.Get(m) / ea.metrics.Get(m), 1.0, 5e-3) << m;
  std::remove(path.c_str());
}

TEST(VehicleModelTest, MeasuredActuatorFileKey) {
  // A 3 Hz first-order lag tabulated (200 rows, 0.01-1000 Hz): the measured
  // path (direct solve) agrees with the rational lag (modal path) to the
  // table's interpolation error.
  const std::string path = TempFile("actuator.csv");
  {
    Actuator lag;
    lag.kind = Actuator::Kind::kLag1;
    lag.bandwidth_hz = 3.0;
    std::ofstream out(path);
    out << "frequency_hz,magnitude,phase_deg\n";
    for (int i = 0; i < 200; ++i) {
      const double f = 0.01 * std::pow(10.0, 5.0 * i / 199.0);
      const std::complex<double> h = lag.Response(6.283185307179586 * f);
      out << f << "," << std::abs(h) << "," << std::arg(h) * 360.0 / 6.283185307179586 << "\n";
    }
  }
  VehicleModel model;
  ParameterSet a = Defaults(model), b = Defaults(model);
  for (ParameterSet* ps : {&a, &b}) {
    ps->Set("control.law", std::string("local"), kHere);
    ps->Set("solver.compute_critical_speed", false, kHere);
  }
  a.Set("actuator.dynamics", std::string("lag1"), kHere);
  a.Set("actuator.bandwidth_hz", 3.0, kHere);
  b.Set("actuator.dynamics", std::string("measured"), kHere);
  b.Set("actuator.file", path, kHere);
  model.Validate(b);
  const Evaluation ea = model.Evaluate(a, {}), eb = model.Evaluate(b, {});
  ASSERT_TRUE(ea.ok() && eb.ok()) << eb.reason;
  for (const char* m :
       {"rms_front_accel_g", "rms_rear_stroke_in", "rms_front_actuator_force_lb", "avg_power_kw"})
    EXPECT_NEAR(eb.metrics.Get(m) / ea.metrics.Get(m), 1.0, 3e-3) << m;
  std::remove(path.c_str());
}

TEST(VehicleModelTest, MeasuredKindsNeedAReadableFile) {
  VehicleModel model;
  ParameterSet ps = Defaults(model);
  ps.Set("actuator.dynamics", std::string("measured"), kHere);
  try {
    model.Validate(ps);
    FAIL() << "no actuator.file accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("actuator.file"), std::string::npos) << e.what();
  }
  ps.Set("actuator.file", TempFile("does-not-exist.csv"), kHere);
  EXPECT_THROW(model.Validate(ps), UserError);
  ParameterSet pt = Defaults(model);
  pt.Set("track.kind", std::string("measured"), kHere);
  EXPECT_THROW(model.Validate(pt), UserError);
  const std::string bad = TempFile("bad-track.csv");
  {
    std::ofstream out(bad);
    out << "wavenumber_rad_per_ft,alignment_in2_per_rad_per_ft,crosslevel_in2_per_rad_per_ft\n"
           "0.01,1e-3,1e-4\n0.02,oops,1e-4\n";
  }
  pt.Set("track.file", bad, kHere);
  try {
    model.Validate(pt);
    FAIL() << "bad cell accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("bad-track.csv"), std::string::npos) << e.what();
  }
  std::remove(bad.c_str());
}

TEST(ModesModelTest, ModalTableBelowTenHertz) {
  ModesModel model;
  ParameterSet ps = Defaults(model);
  const Evaluation ev = model.Evaluate(ps, {});
  ASSERT_TRUE(ev.ok()) << ev.reason;
  const int n = static_cast<int>(ev.metrics.Get("num_modes"));
  EXPECT_GE(n, 3);
  ASSERT_EQ(ev.tables.size(), 1u);
  EXPECT_EQ(ev.tables[0].rows(), static_cast<size_t>(n));
  for (int i = 1; i <= n; ++i) {
    const double f = ev.metrics.Get("mode_" + std::to_string(i) + "_frequency_hz");
    EXPECT_GT(f, 0.0);
    EXPECT_LT(f, 10.0);
  }
  EXPECT_GT(ev.metrics.Get("critical_speed_mph"), 150.0);
}

// A state matrix the eigensolver cannot take (here a massless wheelset: an
// infinite entry) gives no modes, for the model to report as a failed
// evaluation; it used to abort the process.
TEST(ModesModelTest, AnEigensolverFailureIsNoModesNotAnAbort) {
  ModesModel model;
  const VehicleDesign d = DesignFromParameters(Defaults(model));
  LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  m.M(0, 0) = 0.0;
  EXPECT_FALSE(OscillatoryModes(m, {}, {}, 10.0).has_value());
}

}  // namespace
}  // namespace railopt::vehicle

namespace railopt::vehicle {
namespace {

// wheelrail.profile_file: the conicity of contact data, fitted as the profile
// study fits it (eq 2.3.1), replaces vehicle.conicity.
TEST(VehicleModelProfile, ConicityComesFromTheProfileFile) {
  const std::string path = ::testing::TempDir() + "/railopt-profile.csv";
  {
    std::ofstream out(path);
    out << "wheelset_displacement_in,rolling_radius_difference_in\n";
    for (int i = -10; i <= 10; ++i) {
      const double y = 0.05 * i;  // r_L - r_R = 2 lambda y with lambda 0.04
      out << y << "," << 2.0 * 0.04 * y << "\n";
    }
  }
  const VehicleModel model;
  ParameterSet ps(&model.schema());
  const SourceLocation here{"<test>", 1};
  ps.Set("vehicle.conicity", 0.05, here);
  ps.Set("wheelrail.profile_file", path, here);
  model.Validate(ps);
  EXPECT_NEAR(DesignFromParameters(ps).vehicle.conicity, 0.04, 1e-12);
  ps.Set("wheelrail.profile_file", std::string(path + ".missing"), here);
  EXPECT_THROW(model.Validate(ps), UserError);
}

}  // namespace
}  // namespace railopt::vehicle
