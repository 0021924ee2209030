// The linearized actuator (linear_actuator.h) and the linear single mass
// (linear_single_mass.h) against the nonlinear engine: small sinusoids of
// command and of stroke through VALVE.FOR / STROKE.FOR (SimulateValveActuator),
// the first harmonic fitted by least squares, within 5 % of CommandResponse and
// StrokeImpedance at 0.3, 1, 3 and 10 Hz; the airmass model's "pneumatic-linear"
// mode against "pneumatic" at input.scale = 0.1; the realization's DC limits.
// Measured figures: results/linearization-check.md.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/pneumatic/pneumatic_models.h>
#include <railopt/pneumatic/valve_actuator.h>

namespace railopt::pneumatic {
namespace {

using Cx = std::complex<double>;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kTolerance = 0.05;  // the contract: 5 % on the complex response
const double kFrequenciesHz[] = {0.3, 1.0, 3.0, 10.0};
const double kGains[] = {3e-4, 3e-3};  // kf, in^2/lbf

// Table 4.5.1's airspring pair, supply and gas (the defaults of these structs,
// spelled out); a valve that never saturates at these amplitudes.
LinearActuatorOptions ThesisActuator(double kf, double bandwidth_hz) {
  LinearActuatorOptions o;
  o.geometry.kind = ActuatorKind::kAirspring;
  o.geometry.nominal_volume = 150.0;
  o.geometry.volume_gain = 27.3;
  o.geometry.nominal_area = 25.7;
  o.geometry.area_gain = -3.9;
  o.geometry.dead_volume = 0.0;
  o.polytropic_n = 1.4;
  o.gas.k = 1.4;
  o.gas.R = 2.47e5;
  o.gas.g = 386.0;
  o.supply.supply_pressure = 144.7;
  o.supply.exhaust_pressure = 14.7;
  o.supply.temperature = 530.0;
  o.valve.kind = ValveKind::kSpool;
  o.valve.max_area = 10.0;
  o.valve.bandwidth_hz = bandwidth_hz;
  o.feedback = ForceFeedback::kLoadCell;
  o.kf = kf;
  return o;
}

// The nonlinear valve-actuator with the linear actuator's data, starting at its
// operating point (both chambers at P_0), exact pi, tight adaptive integration.
ValveActuatorOptions NonlinearOptions(const LinearActuator& linear) {
  const LinearActuatorOptions& l = linear.options();
  ValveActuatorOptions o;
  o.geometry = l.geometry;
  o.polytropic_n = l.polytropic_n;
  o.initial_pressure = linear.operating_point().pressure;
  o.gas = l.gas;
  o.supply = l.supply;
  o.valve = l.valve;
  o.feedback = l.feedback;
  o.kf = l.kf;
  o.fortran_pi = false;
  o.integrator = IntegratorKind::kAdaptive;
  o.adaptive.rtol = 1e-10;
  o.adaptive.atol = 1e-10;
  o.record_trace = true;
  return o;
}

// Slowest time constant of the realization (s): the settling the fit skips.
double SlowestTimeConstant(const LinearActuator& linear) {
  const ActuatorStateSpace ss = linear.Realize(1.0);
  const Eigen::VectorXcd poles = ss.a.eigenvalues();
  double slowest = 0.0;
  for (Eigen::Index i = 0; i < poles.size(); ++i)
    slowest = std::max(slowest, 1.0 / std::max(1e-12, -poles(i).real()));
  return slowest;
}

// Sets the run's duration and sample interval at f_hz: 10 slowest time
// constants (at least 2 periods) of settling, then an integer number of periods
// (at least 4, at least 1 s) for the fit. Returns the start of the fit window.
double Schedule(const LinearActuator& linear, double f_hz, ValveActuatorOptions* o) {
  const double period = 1.0 / f_hz;
  const double settle =
      period * std::ceil(std::max(2.0 * period, 10.0 * SlowestTimeConstant(linear)) / period);
  const double fit = period * std::max(4.0, std::ceil(1.0 / period));
  o->duration = settle + fit;
  o->dt = period / 400.0;
  return settle;
}

const std::vector<double>& Column(const Trace& trace, const std::string& name) {
  const auto it = std::find(trace.columns.begin(), trace.columns.end(), name);
  EXPECT_NE(it, trace.columns.end()) << name;
  return trace.data[static_cast<size_t>(it - trace.columns.begin())];
}

// First harmonic at w of x over t >= t0: least squares of a cos wt + b sin wt +
// c + d (t - t0) (the trend absorbs a slow drift of the mean); the phasor
// X = a - j b, x = Re(X e^{jwt}).
Cx FirstHarmonic(const Trace& trace, const std::string& name, double w, double t0) {
  const std::vector<double>& t = Column(trace, "time_s");
  const std::vector<double>& x = Column(trace, name);
  Eigen::Index first = 0;
  while (first < static_cast<Eigen::Index>(t.size()) && t[static_cast<size_t>(first)] < t0 - 1e-12)
    ++first;
  const Eigen::Index n = static_cast<Eigen::Index>(t.size()) - first;
  // The last sample closes the integer number of periods: drop it.
  const Eigen::Index rows = n - 1;
  Eigen::MatrixXd basis(rows, 4);
  Eigen::VectorXd rhs(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double ti = t[static_cast<size_t>(first + i)];
    basis(i, 0) = std::cos(w * ti);
    basis(i, 1) = std::sin(w * ti);
    basis(i, 2) = 1.0;
    basis(i, 3) = ti - t0;
    rhs(i) = x[static_cast<size_t>(first + i)];
  }
  const Eigen::Vector4d coef = basis.colPivHouseholderQr().solve(rhs);
  return Cx(coef(0), -coef(1));
}

double RelativeError(Cx measured, Cx model) { return std::abs(measured - model) / std::abs(model); }

// True when SimulateValveActuator models the spool's first-order response: at
// t = 0 the lagged spool is closed (s(0) = 0) while an instantaneous one is
// already open to kf e.
bool NonlinearHasSpoolLag() {
  const LinearActuator linear(ThesisActuator(3e-4, 1.0));
  ValveActuatorOptions o = NonlinearOptions(linear);
  o.desired_force = 100.0;
  o.desired_frequency = 0.0;
  o.integrator = IntegratorKind::kRk4;
  o.duration = 0.001;
  o.dt = 0.0005;
  const ValveActuatorResult r = SimulateValveActuator(o);
  return r.ok && std::abs(Column(r.trace, "aeff_in2").front()) < 0.5 * o.kf * o.desired_force;
}

// F / F_des of the nonlinear valve-step run with F_des = 30 cos(2 pi f t), no stroke.
Cx NonlinearCommandResponse(const LinearActuator& linear, double f_hz) {
  ValveActuatorOptions o = NonlinearOptions(linear);
  o.desired_force = 30.0;  // lbf: 1 % of the actuator's ~3000 lbf
  o.desired_frequency = f_hz;
  o.stroke_velocity = 0.0;
  const double t0 = Schedule(linear, f_hz, &o);
  const ValveActuatorResult r = SimulateValveActuator(o);
  EXPECT_TRUE(r.ok) << r.reason;
  if (!r.ok) return Cx(0.0);
  return FirstHarmonic(r.trace, "force_lb", kTwoPi * f_hz, t0) / o.desired_force;
}

// F / y of the nonlinear stroke-disturbance run with y = 0.015 sin(2 pi f t) in.
Cx NonlinearStrokeImpedance(const LinearActuator& linear, double f_hz) {
  ValveActuatorOptions o = NonlinearOptions(linear);
  const double w = kTwoPi * f_hz;
  o.desired_force = 0.0;
  o.stroke_velocity = 0.015 * w;  // v = V_p cos wt from y(0) = 0: y = (V_p / w) sin wt
  o.stroke_frequency = f_hz;
  const double t0 = Schedule(linear, f_hz, &o);
  const ValveActuatorResult r = SimulateValveActuator(o);
  EXPECT_TRUE(r.ok) << r.reason;
  if (!r.ok) return Cx(0.0);
  return FirstHarmonic(r.trace, "force_lb", w, t0) / FirstHarmonic(r.trace, "stroke_in", w, t0);
}

enum class Check { kCommand, kStroke };

void ExpectLinearizationMatches(Check check, double bandwidth_hz) {
  for (const double kf : kGains) {
    const LinearActuator linear(ThesisActuator(kf, bandwidth_hz));
    for (const double f : kFrequenciesHz) {
      const double w = kTwoPi * f;
      const Cx model =
          check == Check::kCommand ? linear.CommandResponse(w) : linear.StrokeImpedance(w);
      const Cx measured = check == Check::kCommand ? NonlinearCommandResponse(linear, f)
                                                   : NonlinearStrokeImpedance(linear, f);
      const double error = RelativeError(measured, model);
      std::printf(
          "%s kf=%g f_v=%g Hz f=%g Hz: linear %.5g @ %.2f deg, nonlinear %.5g @ %.2f deg, "
          "|H_nl/H_lin - 1| = %.3g %%\n",
          check == Check::kCommand ? "command" : "stroke", kf, bandwidth_hz, f, std::abs(model),
          std::arg(model) * 180.0 / std::numbers::pi, std::abs(measured),
          std::arg(measured) * 180.0 / std::numbers::pi, 100.0 * error);
      EXPECT_LE(error, kTolerance) << "kf " << kf << ", f " << f << " Hz, valve " << bandwidth_hz
                                   << " Hz: linear " << model << ", nonlinear " << measured;
    }
  }
}

TEST(LinearizationTest, CommandResponseMatchesNonlinearValveStep) {
  ExpectLinearizationMatches(Check::kCommand, 0.0);
}

TEST(LinearizationTest, StrokeImpedanceMatchesNonlinearStrokeDisturbance) {
  ExpectLinearizationMatches(Check::kStroke, 0.0);
}

// A 20 Hz spool: needs ValveOptions::bandwidth_hz in the nonlinear simulation.
TEST(LinearizationTest, CommandResponseMatchesNonlinearWithSpoolLag) {
  if (!NonlinearHasSpoolLag()) GTEST_SKIP() << "SimulateValveActuator has no spool lag yet";
  ExpectLinearizationMatches(Check::kCommand, 20.0);
}

TEST(LinearizationTest, StrokeImpedanceMatchesNonlinearWithSpoolLag) {
  if (!NonlinearHasSpoolLag()) GTEST_SKIP() << "SimulateValveActuator has no spool lag yet";
  ExpectLinearizationMatches(Check::kStroke, 20.0);
}

// The airmass model, studies/airmass.toml's values (the schema's defaults, set
// here where they matter) at input.scale = 0.1.
Evaluation RunAirmass(const std::string& mode, double kf, double bandwidth_hz) {
  const auto model = MakeAirmassModel();
  ParameterSet p(&model->schema());
  const SourceLocation here{"linearization_test", 1};
  p.Set("actuator.mode", mode, here);
  p.Set("actuator.kf", kf, here);
  p.Set("actuator.initial_pressure", 117.2, here);
  p.Set("actuator.polytropic_n", 1.4, here);
  p.Set("valve.kind", std::string("spool"), here);
  p.Set("valve.max_area", 1.0, here);
  if (bandwidth_hz > 0.0) p.Set("valve.bandwidth_hz", bandwidth_hz, here);
  p.Set("vehicle.ksy", 2500.0, here);
  p.Set("vehicle.csy", 200.0, here);
  p.Set("control.cv", -750.0, here);
  p.Set("control.ca", -33.3, here);
  p.Set("input.scale", 0.1, here);
  p.Set("sim.duration", 6.3, here);
  p.Set("sim.dt", 0.0005, here);
  p.Set("sim.integrator", std::string("adaptive"), here);
  model->Validate(p);
  return model->Evaluate(p, EvaluationOptions());
}

void ExpectSingleMassMatches(double bandwidth_hz) {
  const char* const asserted[] = {"rms_accel_g", "rms_stroke_in", "rms_force_lb", "rms_aeff_in2"};
  const char* const reported[] = {"rms_displacement_in",  "rms_desired_force_lb", "peak_accel_g",
                                  "peak_aeff_in2",        "avg_flow_lbm_s",       "peak_flow_lbm_s",
                                  "mean_pressure_a_psia", "mean_pressure_b_psia"};
  for (const double kf : kGains) {
    const Evaluation nonlinear = RunAirmass("pneumatic", kf, bandwidth_hz);
    const Evaluation linear = RunAirmass("pneumatic-linear", kf, bandwidth_hz);
    ASSERT_TRUE(nonlinear.ok()) << nonlinear.reason;
    ASSERT_TRUE(linear.ok()) << linear.reason;
    auto show = [&](const char* metric) {
      const double nl = nonlinear.metrics.Get(metric), li = linear.metrics.Get(metric);
      std::printf("single mass kf=%g f_v=%g Hz %-22s nonlinear %.6g linear %.6g (%+.2f %%)\n", kf,
                  bandwidth_hz, metric, nl, li, 100.0 * (li / nl - 1.0));
      return std::abs(li / nl - 1.0);
    };
    for (const char* metric : asserted) EXPECT_LE(show(metric), kTolerance) << kf << " " << metric;
    for (const char* metric : reported) show(metric);
    // The frequency-domain models' Gaussian estimate of the flow, fill_gain
    // sqrt(2/pi) rms(A), against the time average of fill_gain |A| (reported only:
    // the six sines are not Gaussian).
    LinearActuatorOptions lo = ThesisActuator(kf, bandwidth_hz);
    lo.valve.max_area = 1.0;
    const double rms_area = linear.metrics.Get("rms_aeff_in2");
    const double lbm_per_weight = units::kStandardGravity / lo.gas.g;
    const double gaussian =
        LinearActuator(lo).Statistics(rms_area, rms_area, 1.0).mean_supply_flow * lbm_per_weight;
    std::printf(
        "single mass kf=%g f_v=%g Hz Gaussian avg_flow_lbm_s %.6g (%+.2f %% of the linear run)\n",
        kf, bandwidth_hz, gaussian,
        100.0 * (gaussian / linear.metrics.Get("avg_flow_lbm_s") - 1.0));
  }
}

TEST(LinearizationTest, LinearSingleMassMatchesNonlinearAtSmallInput) {
  ExpectSingleMassMatches(0.0);
}

TEST(LinearizationTest, LinearSingleMassMatchesNonlinearWithSpoolLag) {
  if (MakeAirmassModel()->schema().Find("valve.bandwidth_hz") == nullptr || !NonlinearHasSpoolLag())
    GTEST_SKIP() << "the nonlinear engine has no spool lag yet";
  ExpectSingleMassMatches(20.0);
}

// The mode behind the Model interface: every integrator, the trace, the checks.
TEST(LinearizationTest, PneumaticLinearModeIntegratorsTraceAndChecks) {
  const auto model = MakeAirmassModel();
  const SourceLocation here{"linearization_test", 2};
  ParameterSet p(&model->schema());
  p.Set("actuator.mode", std::string("pneumatic-linear"), here);
  p.Set("input.scale", 0.1, here);
  model->Validate(p);
  EvaluationOptions tables;
  tables.record_tables = true;
  const Evaluation adaptive = model->Evaluate(p, tables);
  ASSERT_TRUE(adaptive.ok()) << adaptive.reason;
  ASSERT_EQ(adaptive.tables.size(), 1u);
  EXPECT_EQ(adaptive.tables[0].rows(), 12601u);  // 6.3 s at 0.5 ms, both ends
  EXPECT_EQ(adaptive.tables[0].columns.back(), "accel_g");
  for (const std::string& name : model->metric_names())
    EXPECT_NE(adaptive.metrics.Find(name), nullptr) << name;
  for (const char* integrator : {"rk4", "dysys-rk4"}) {
    p.Set("sim.integrator", std::string(integrator), here);
    const Evaluation fixed = model->Evaluate(p, EvaluationOptions());
    ASSERT_TRUE(fixed.ok()) << fixed.reason;
    for (const char* metric : {"rms_accel_g", "rms_stroke_in", "rms_force_lb", "rms_aeff_in2"})
      EXPECT_NEAR(fixed.metrics.Get(metric), adaptive.metrics.Get(metric),
                  1e-4 * adaptive.metrics.Get(metric))
          << integrator << " " << metric;
  }
  // The linearization needs a spool valve and no failure state but zero-command.
  p.Set("valve.kind", std::string("bang-bang"), here);
  EXPECT_THROW(model->Validate(p), UserError);
  p.Set("valve.kind", std::string("spool"), here);
  p.Set("failure", std::string("closed"), here);
  EXPECT_THROW(model->Validate(p), UserError);
  p.Set("failure", std::string("zero-command"), here);
  model->Validate(p);
  const Evaluation zero = model->Evaluate(p, EvaluationOptions());
  ASSERT_TRUE(zero.ok()) << zero.reason;
  EXPECT_EQ(zero.metrics.Get("rms_desired_force_lb"), 0.0);
}

TEST(LinearizationTest, ResponsesEqualTheStateSpaceSolve) {
  // The command response and the stroke impedance are evaluated in closed form
  // for the one- and two-state realizations: against (jw I - A)^-1 by LU.
  for (const double bandwidth_hz : {0.0, 20.0})
    for (const double n_gain : {1.0, 0.3}) {
      const LinearActuator linear(ThesisActuator(3e-3, bandwidth_hz));
      const ActuatorStateSpace ss = linear.Realize(n_gain);
      ASSERT_EQ(ss.num_states(), bandwidth_hz > 0.0 ? 2 : 1);
      for (const double f : {0.01, 1.0, 30.0, 1000.0}) {
        const double w = kTwoPi * f;
        const Eigen::MatrixXcd z =
            Cx(0.0, w) * Eigen::MatrixXcd::Identity(ss.num_states(), ss.num_states()) -
            ss.a.cast<Cx>();
        const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(z);
        const Cx command = (ss.c.cast<Cx>() * lu.solve(ss.b_cmd.cast<Cx>()))(0);
        const Eigen::VectorXcd b_stroke = ss.b_y.cast<Cx>() + Cx(0.0, w) * ss.b_v.cast<Cx>();
        const Cx through_states = (ss.c.cast<Cx>() * lu.solve(b_stroke))(0);
        const Cx stroke = through_states + ss.d_y;
        // At low frequency the two parts nearly cancel: rounding is relative to them.
        const double stroke_scale = std::abs(through_states) + std::abs(ss.d_y);
        EXPECT_LT(std::abs(linear.CommandResponse(w, n_gain) - command), 1e-12 * std::abs(command))
            << f << " Hz, bandwidth " << bandwidth_hz;
        EXPECT_LT(std::abs(linear.StrokeImpedance(w, n_gain) - stroke), 1e-12 * stroke_scale)
            << f << " Hz, bandwidth " << bandwidth_hz;
      }
    }
}

TEST(LinearizationTest, RealizationDcLimits) {
  for (const double bandwidth_hz : {0.0, 20.0}) {
    for (const ForceFeedback feedback : {ForceFeedback::kLoadCell, ForceFeedback::kPressure}) {
      LinearActuatorOptions o = ThesisActuator(3e-4, bandwidth_hz);
      o.feedback = feedback;
      const LinearActuator linear(o);
      // The force loop integrates the error: F / F_des -> 1 at DC.
      EXPECT_LT(std::abs(linear.CommandResponse(1e-7) - 1.0), 1e-6) << bandwidth_hz;
      // The closed chamber (kf = 0): F / y = 2 C_ap P_0 - 2 n P_0 A_vo A_po / V_0.
      o.kf = 0.0;
      for (const double n : {1.0, 1.4}) {
        o.polytropic_n = n;
        const LinearActuator closed(o);
        const double p0 = closed.operating_point().pressure;
        const ActuatorGeometry& g = o.geometry;
        const double physics = 2.0 * g.area_gain * p0 -
                               2.0 * n * p0 * g.volume_gain * g.nominal_area / g.nominal_volume;
        const Cx z = closed.StrokeImpedance(1e-6);
        EXPECT_NEAR(z.real(), physics, 1e-9 * std::abs(physics)) << n << " " << bandwidth_hz;
        EXPECT_NEAR(z.imag(), 0.0, 1e-9 * std::abs(physics));
        EXPECT_LT(physics, 0.0);  // the force on the carbody opposes a positive stroke
      }
    }
  }
  // The operating point is where a chamber's fill and vent gains are equal.
  const LinearActuator linear(ThesisActuator(3e-4, 0.0));
  const ActuatorOperatingPoint& op = linear.operating_point();
  EXPECT_NEAR(op.fill_gain, op.vent_gain, 1e-9 * op.fill_gain);
  EXPECT_GT(op.pressure, 14.7);
  EXPECT_LT(op.pressure, 144.7);
}

}  // namespace
}  // namespace railopt::pneumatic
