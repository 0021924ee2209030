// The spool valve's first-order response, valve.bandwidth_hz (docs/pneumatic.md,
// "Valve bandwidth"): ds/dt = 2 pi f_v (clamp(k_f e, -A_max, A_max) - s), s(0) = 0,
// the valve's area s; 0 = the instantaneous valve, bit for bit.
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <railopt/core/error.h>
#include <railopt/model/model_registry.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/pneumatic_models.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {
namespace {

using Settings = std::map<std::string, ParameterValue>;

Evaluation EvaluateModel(const std::string& model_name, const Settings& settings,
                         bool tables = false) {
  const auto model = MakeModel(model_name);
  ParameterSet p(&model->schema());
  for (const auto& [key, value] : settings) p.Set(key, value, SourceLocation{});
  model->Validate(p);
  EvaluationOptions eo;
  eo.record_tables = tables;
  Evaluation e = model->Evaluate(p, eo);
  EXPECT_TRUE(e.ok()) << model_name << ": " << e.reason;
  return e;
}

Settings With(Settings base, const Settings& more) {
  for (const auto& [key, value] : more) base[key] = value;
  return base;
}

const std::vector<double>& Column(const Evaluation& e, const std::string& name) {
  static const std::vector<double> kEmpty;
  if (e.tables.empty()) return kEmpty;
  const Table& t = e.tables.front();
  for (size_t c = 0; c < t.columns.size(); ++c) {
    if (t.columns[c] == name) return t.data[c];
  }
  ADD_FAILURE() << "no column " << name;
  return kEmpty;
}

double RiseTime(const Settings& settings) {
  const Evaluation e = EvaluateModel("valve-step", settings);
  return e.ok() ? e.metrics.Get("rise_time_s") : std::numeric_limits<double>::quiet_NaN();
}

TEST(ValveBandwidthTest, KeyAndOptionValidation) {
  for (const std::string name : {"airmass", "valve-step", "stroke-disturbance"}) {
    const auto model = MakeModel(name);
    const ParameterSpec* spec = model->schema().Find("valve.bandwidth_hz");
    ASSERT_NE(spec, nullptr) << name;
    EXPECT_EQ(spec->unit, "Hz");
    EXPECT_EQ(std::get<double>(spec->default_value), 0.0);
    ParameterSet p(&model->schema());
    EXPECT_THROW(p.Set("valve.bandwidth_hz", -1.0, SourceLocation{"f.toml", 2}), UserError);
  }
  ValveOptions v;
  EXPECT_TRUE(v.IsValid(nullptr));
  EXPECT_FALSE(v.SpoolLagged());
  v.bandwidth_hz = 25.0;
  EXPECT_TRUE(v.IsValid(nullptr));
  EXPECT_TRUE(v.SpoolLagged());
  for (double bad :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    v.bandwidth_hz = bad;
    std::string error;
    EXPECT_FALSE(v.IsValid(&error)) << bad;
    EXPECT_NE(error.find("bandwidth"), std::string::npos);
  }
}

TEST(ValveBandwidthTest, ZeroBandwidthIsTheInstantaneousValveExactly) {
  // Setting the key to 0 takes the same code path as leaving it untouched: every
  // metric and every trace value equal, for each model and integrator.
  for (const std::string name : {"airmass", "valve-step", "stroke-disturbance"}) {
    for (const std::string integrator : {"dysys-rk4", "rk4", "adaptive"}) {
      const Settings base = {{"sim.integrator", integrator}};
      const Evaluation untouched = EvaluateModel(name, base, true);
      const Evaluation zero = EvaluateModel(name, With(base, {{"valve.bandwidth_hz", 0.0}}), true);
      ASSERT_TRUE(untouched.ok() && zero.ok());
      const auto model = MakeModel(name);
      for (const std::string& metric : model->metric_names()) {
        EXPECT_EQ(untouched.metrics.Get(metric), zero.metrics.Get(metric))
            << name << " " << integrator << " " << metric;
      }
      ASSERT_EQ(untouched.tables.size(), 1u);
      ASSERT_EQ(zero.tables.size(), 1u);
      EXPECT_EQ(untouched.tables[0].columns, zero.tables[0].columns);
      EXPECT_EQ(untouched.tables[0].data, zero.tables[0].data) << name << " " << integrator;
    }
  }
}

TEST(ValveBandwidthTest, VeryFastSpoolConvergesToTheInstantaneousValve) {
  // The lag's corner far above the force loop's (~15 Hz): the error-controlled
  // integrator resolves the spool's microsecond time constant.
  const Settings airmass = {{"sim.integrator", std::string("adaptive")}};
  const double instant = EvaluateModel("airmass", airmass).metrics.Get("rms_accel_g");
  const double fast = EvaluateModel("airmass", With(airmass, {{"valve.bandwidth_hz", 1.0e4}}))
                          .metrics.Get("rms_accel_g");
  EXPECT_NEAR(fast, instant, 0.005 * instant);
  EXPECT_NE(fast, instant);  // the lag is really simulated

  const Settings step = {{"sim.integrator", std::string("adaptive")}};
  const double rise = RiseTime(step);
  const double rise_fast = RiseTime(With(step, {{"valve.bandwidth_hz", 1.0e5}}));
  EXPECT_NEAR(rise_fast, rise, 0.005 * rise);
  EXPECT_NE(rise_fast, rise);
}

TEST(ValveBandwidthTest, SaturatedValveRiseTimeGrowsAsBandwidthFallsAboveItsLowerBound) {
  // k_f = 0.01 in^2/lbf and A_max = 0.05 in^2: the 1414 lb step commands 14 in^2,
  // so the valve is saturated until the force is within A_max/k_f = 5 lb of the
  // step. The response is flow-limited (a ramp), and a first-order lag delays a
  // ramp: the rise time grows as the bandwidth falls.
  const Settings base = {
      {"sim.integrator", std::string("adaptive")}, {"valve.max_area", 0.05}, {"actuator.kf", 0.01}};
  const double instant = RiseTime(base);
  const double f50 = RiseTime(With(base, {{"valve.bandwidth_hz", 50.0}}));
  const double f5 = RiseTime(With(base, {{"valve.bandwidth_hz", 5.0}}));
  const double f1 = RiseTime(With(base, {{"valve.bandwidth_hz", 1.0}}));
  EXPECT_LT(instant, f50);
  EXPECT_LT(f50, f5);
  EXPECT_LT(f5, f1);

  // Lower bound. No stroke: dP/dt = n H/V W per chamber, F = A_po (P_a - P_b).
  // Before the first crossing of 0.95 F_p the command is > 0, so s >= 0, chamber a
  // fills from the supply and b only exhausts (P_b <= P_0). The weight flow per unit
  // area is at most the choked c2 P_u/sqrt(T) (f1 <= 1, eq 4.4.11), so
  //   dF/dt <= G s,  G = A_po n H c2 (P_s + P_0) / (V_o sqrt(T)),  H = R T/g,
  // and s <= A_max (1 - exp(-w t)) (w = 2 pi f_v; the lag's input is <= A_max), so
  //   F(t) <= G A_max (t - (1 - exp(-w t))/w).
  // The rise time is at least the t* where the right side reaches 0.95 F_p; for
  // the instantaneous valve (w -> inf) t* = 0.95 F_p/(G A_max).
  const GasProperties gas;
  const double c2 = OrificeFlow(gas).c2();
  const double T = 530.0, ps = 144.7, p0 = 117.2, apo = 25.7, vo = 150.0, n = 1.4;
  const double G = apo * n * (gas.R * T / gas.g) * c2 * (ps + p0) / (vo * std::sqrt(T));
  const double target = 0.95 * 1414.0 / (G * 0.05);
  auto bound = [target](double f) {
    const double w = 2.0 * std::numbers::pi * f;
    double lo = 0.0, hi = 10.0;  // t - (1 - e^{-wt})/w increases in t
    for (int i = 0; i < 100; ++i) {
      const double t = 0.5 * (lo + hi);
      (t - (1.0 - std::exp(-w * t)) / w < target ? lo : hi) = t;
    }
    return lo;
  };
  EXPECT_GE(instant, target);
  EXPECT_GE(f50, bound(50.0));
  EXPECT_GE(f5, bound(5.0));
  EXPECT_GE(f1, bound(1.0));
  // The slow spool sets the time scale: t* ~ sqrt(2 t*_instant / w) >> t*_instant.
  EXPECT_GT(bound(1.0), 2.5 * target);
}

TEST(ValveBandwidthTest, UnsaturatedLoopBecomesSecondOrderSoTheRiseTimeIsNotMonotonic) {
  // A_max = 10 in^2 never saturates. With a constant plant gain the chambers
  // integrate the area (dF/dt = K s), the instantaneous loop is first order
  // (w_c = K k_f, t_95 = 3/w_c: 32 ms, w_c ~ 93 rad/s), and the lag makes it
  // F'' + w_v F' + w_v w_c F = w_v w_c F_p: w_n^2 = w_c w_v, zeta = sqrt(w_v/w_c)/2.
  // A fast valve lowers the damping and reaches 95 % sooner (50 Hz: zeta 0.92);
  // a valve slower than the loop (5 Hz and below) slows it, t ~ 1/w_n.
  const Settings base = {{"sim.integrator", std::string("adaptive")}};
  const double instant = RiseTime(base);
  const double f50 = RiseTime(With(base, {{"valve.bandwidth_hz", 50.0}}));
  const double f5 = RiseTime(With(base, {{"valve.bandwidth_hz", 5.0}}));
  const double f2 = RiseTime(With(base, {{"valve.bandwidth_hz", 2.0}}));
  const double f1 = RiseTime(With(base, {{"valve.bandwidth_hz", 1.0}}));
  EXPECT_LT(f50, instant);
  EXPECT_LT(instant, f5);
  EXPECT_LT(f5, f2);
  EXPECT_LT(f2, f1);
}

TEST(ValveBandwidthTest, SaturatedSpoolAreaIsTheFirstOrderStepResponse) {
  // With the command saturated at +A_max the spool obeys ds/dt = w (A_max - s),
  // s(0) = 0: the traced aeff is A_max (1 - exp(-w t)), whatever the integrator
  // (the DYSYS block holds the saturated command; the spool is an ODE state).
  const double amax = 0.05, kf = 0.01, fv = 20.0, force = 1414.0;
  const double w = 2.0 * std::numbers::pi * fv;
  for (const std::string integrator : {"dysys-rk4", "rk4", "adaptive"}) {
    const Evaluation e = EvaluateModel("valve-step",
                                       {{"sim.integrator", integrator},
                                        {"valve.max_area", amax},
                                        {"actuator.kf", kf},
                                        {"valve.bandwidth_hz", fv}},
                                       true);
    ASSERT_TRUE(e.ok());
    const auto& time = Column(e, "time_s");
    const auto& aeff = Column(e, "aeff_in2");
    const auto& f = Column(e, "force_lb");
    ASSERT_FALSE(time.empty());
    EXPECT_EQ(aeff[0], 0.0);
    for (double t : {0.005, 0.01, 0.02, 0.04, 0.05}) {
      const size_t i = static_cast<size_t>(std::lround(t / 0.0005));
      ASSERT_LT(i, time.size());
      ASSERT_NEAR(time[i], t, 1e-12);
      ASSERT_LT(f[i], force - amax / kf) << "premise: command saturated at t = " << t;
      const double expected = amax * (1.0 - std::exp(-w * t));
      EXPECT_NEAR(aeff[i], expected, 0.01 * expected) << integrator << " t = " << t;
    }
    for (double a : aeff) EXPECT_LE(std::abs(a), amax);
  }
}

TEST(ValveBandwidthTest, AirmassTracesTheSpoolArea) {
  const Settings base = {{"sim.integrator", std::string("dysys-rk4")},
                         {"sim.duration", 1.0},
                         {"valve.bandwidth_hz", 20.0}};
  const Evaluation e = EvaluateModel("airmass", base, true);
  ASSERT_TRUE(e.ok());
  const auto& aeff = Column(e, "aeff_in2");
  ASSERT_FALSE(aeff.empty());
  EXPECT_EQ(aeff[0], 0.0);  // s(0) = 0; the instantaneous valve opens at once
  const Evaluation instant =
      EvaluateModel("airmass", With(base, {{"valve.bandwidth_hz", 0.0}}), true);
  EXPECT_GT(std::abs(Column(instant, "aeff_in2")[0]), 0.0);
  // The lag is simulated in the vehicle loop too.
  EXPECT_NE(e.metrics.Get("rms_accel_g"), instant.metrics.Get("rms_accel_g"));
  for (double a : aeff) EXPECT_LE(std::abs(a), 1.0);
}

TEST(ValveBandwidthTest, FailureStatesOverrideTheSpool) {
  // closed, supply, atmosphere and split set the valve at once (section 5.6), as
  // with the instantaneous valve: the lag does not apply to them.
  const Settings base = {{"sim.integrator", std::string("dysys-rk4")},
                         {"valve.max_area", 0.05},
                         {"valve.bandwidth_hz", 5.0},
                         {"sim.duration", 0.1}};
  for (const std::string failure : {"closed", "split"}) {
    const auto model = MakeModel("stroke-disturbance");
    ParameterSet p(&model->schema());
    for (const auto& [key, value] : With(base, {{"failure", failure}}))
      p.Set(key, value, SourceLocation{});
    model->Validate(p);
    EvaluationOptions eo;
    eo.record_tables = true;
    const Evaluation e = model->Evaluate(p, eo);
    ASSERT_TRUE(e.ok()) << e.reason;
    const double expected = failure == "closed" ? 0.0 : 0.05;
    for (double a : Column(e, "aeff_in2")) EXPECT_EQ(a, expected) << failure;
  }
}

TEST(ValveBandwidthTest, BangBangWithBandwidthIsAUserError) {
  for (const std::string name : {"airmass", "valve-step", "stroke-disturbance"}) {
    const auto model = MakeModel(name);
    ParameterSet p(&model->schema());
    p.Set("valve.kind", std::string("bang-bang"), SourceLocation{"f.toml", 3});
    model->Validate(p);  // bandwidth 0: fine
    p.Set("valve.bandwidth_hz", 10.0, SourceLocation{"f.toml", 7});
    try {
      model->Validate(p);
      ADD_FAILURE() << name << ": expected UserError";
    } catch (const UserError& error) {
      EXPECT_EQ(error.key(), "valve.bandwidth_hz") << name;
      EXPECT_EQ(error.where().line, 7);
      EXPECT_NE(error.message().find("spool"), std::string::npos);
    }
  }
}

TEST(ValveBandwidthTest, FixedStepBeyondTheSpoolsStabilityLimitIsAUserError) {
  // RK4 is stable on ds/dt = -w s for w dt <= 2.785: 1e4 Hz needs dt <= 44 us.
  const auto model = MakeModel("valve-step");
  ParameterSet p(&model->schema());
  p.Set("valve.bandwidth_hz", 1.0e4, SourceLocation{"f.toml", 4});
  model->Validate(p);  // adaptive (the default): fine
  for (const std::string integrator : {"dysys-rk4", "rk4"}) {
    p.Set("sim.integrator", integrator, SourceLocation{});
    p.Set("sim.dt", 0.0005, SourceLocation{});
    try {
      model->Validate(p);
      ADD_FAILURE() << integrator << ": expected UserError";
    } catch (const UserError& error) {
      EXPECT_EQ(error.key(), "valve.bandwidth_hz");
      EXPECT_NE(error.message().find("sim.dt"), std::string::npos);
    }
    p.Set("sim.dt", 4.0e-5, SourceLocation{});
    model->Validate(p);
  }
  // Airmass' passive and ideal actuators have no valve to integrate.
  const auto airmass = MakeModel("airmass");
  ParameterSet q(&airmass->schema());
  q.Set("valve.bandwidth_hz", 1.0e4, SourceLocation{});
  q.Set("sim.integrator", std::string("dysys-rk4"), SourceLocation{});
  q.Set("actuator.mode", std::string("passive"), SourceLocation{});
  airmass->Validate(q);
  q.Set("actuator.mode", std::string("pneumatic"), SourceLocation{});
  EXPECT_THROW(airmass->Validate(q), UserError);
}

}  // namespace
}  // namespace railopt::pneumatic
