#include "linear_single_mass.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/ode/adaptive.h>
#include <railopt/ode/rk4.h>

namespace railopt::pneumatic {

LinearActuatorOptions LinearActuatorOptionsOf(const SingleMassOptions& o) {
  LinearActuatorOptions a;
  a.geometry = o.geometry;
  a.polytropic_n = o.polytropic_n;
  a.gas = o.gas;
  a.supply = o.supply;
  a.valve = o.valve;
  a.feedback = o.feedback;
  a.kf = o.kf;
  return a;
}

bool IsValidLinearSingleMass(const SingleMassOptions& o, std::string* error) {
  SingleMassOptions checked = o;
  checked.mode = ActuatorMode::kPneumatic;  // the ideal mode's singularity is not ours
  if (!checked.IsValid(error)) return false;
  if (o.failure != Failure::kNone && o.failure != Failure::kZeroCommand) {
    if (error) *error = "the linearized actuator has no failure state but zero-command";
    return false;
  }
  return LinearActuatorOptionsOf(o).IsValid(error);
}

namespace {

// The realization in fixed-size arrays (NS = 1 instantaneous valve, 2 lagged).
template <size_t NS>
struct Realization {
  std::array<std::array<double, NS>, NS> a{};
  std::array<double, NS> b_cmd{}, b_y{}, b_v{}, c{}, c_area{};
  double d_y = 0.0, d_area = 0.0, d_area_y = 0.0;

  explicit Realization(const ActuatorStateSpace& ss) {
    RAILOPT_CHECK(ss.num_states() == static_cast<int>(NS), "realization size");
    for (size_t i = 0; i < NS; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      for (size_t j = 0; j < NS; ++j) a[i][j] = ss.a(ii, static_cast<Eigen::Index>(j));
      b_cmd[i] = ss.b_cmd(ii);
      b_y[i] = ss.b_y(ii);
      b_v[i] = ss.b_v(ii);
      c[i] = ss.c(ii);
      c_area[i] = ss.c_area(ii);
    }
    d_y = ss.d_y;
    d_area = ss.d_area;
    d_area_y = ss.d_area_y;
  }
};

// Everything of one evaluation at (t, state).
struct Point {
  double yt = 0, vt = 0, stroke = 0, stroke_rate = 0;
  double force = 0, desired = 0, accel = 0, area = 0;
};

template <size_t NS>
class LinearSingleMass {
 public:
  static constexpr size_t kN = 2 + NS;  // y_c, v_c, xi
  using State = ode::State<kN>;

  LinearSingleMass(const SingleMassOptions& o, const ActuatorStateSpace& ss)
      : o_(o), r_(ss), inv_mass_(1.0 / o.mass) {}

  void Evaluate(const State& x, double yt, double vt, Point* p) const {
    p->yt = yt;
    p->vt = vt;
    p->stroke = x[0] - yt;
    p->stroke_rate = x[1] - vt;
    double force = r_.d_y * p->stroke;
    for (size_t j = 0; j < NS; ++j) force += r_.c[j] * x[2 + j];
    p->force = force;
    // No command-to-force feedthrough: the acceleration the accelerometer sees is explicit.
    p->accel = (o_.stiffness * (yt - x[0]) + o_.damping * (vt - x[1]) + force) * inv_mass_;
    p->desired = o_.failure == Failure::kZeroCommand ? 0.0 : o_.cv * x[1] + o_.ca * p->accel;
    double area = r_.d_area * p->desired + r_.d_area_y * p->stroke;
    for (size_t j = 0; j < NS; ++j) area += r_.c_area[j] * x[2 + j];
    p->area = area;
  }

  void Derivative(const State& x, const Point& p, State& dxdt) const {
    dxdt[0] = x[1];
    dxdt[1] = p.accel;
    for (size_t i = 0; i < NS; ++i) {
      double d = r_.b_cmd[i] * p.desired + r_.b_y[i] * p.stroke + r_.b_v[i] * p.stroke_rate;
      for (size_t j = 0; j < NS; ++j) d += r_.a[i][j] * x[2 + j];
      dxdt[2 + i] = d;
    }
  }

 private:
  const SingleMassOptions& o_;
  Realization<NS> r_;
  double inv_mass_;
};

template <size_t NS>
SingleMassResult Run(const SingleMassOptions& options, const LinearActuator& actuator) {
  using Model = LinearSingleMass<NS>;
  constexpr size_t kN = Model::kN;
  using State = typename Model::State;
  SingleMassResult result;
  const Model model(options, actuator.Realize(1.0));
  const ActuatorOperatingPoint& op = actuator.operating_point();
  const double g = options.gas.g;
  const double lbm_per_weight = units::kStandardGravity / g;  // lbf/s of weight -> lbm/s
  const long steps = std::lround(options.duration / options.dt);
  const double stroke_limit = Actuator(options.geometry).StrokeLimit();

  Trace& trace = result.trace;
  if (options.record_trace) StartSingleMassTrace(steps, &trace);

  // The statistics of SimulateSingleMass, in its order.
  RunningStatsBlock<11> stats;
  PeakBlock<5> settled;
  auto record = [&](double t, const State& x) -> bool {
    Point p;
    double yt, vt;
    options.input.Evaluate(t, &yt, &vt);
    model.Evaluate(x, yt, vt, &p);
    const double pa = op.pressure + 0.5 * x[2], pb = op.pressure - 0.5 * x[2];
    if (std::abs(p.stroke) >= stroke_limit) {
      result.ok = false;
      result.infeasible = true;
      result.reason = "stroke " + std::to_string(p.stroke) + " in at t = " + std::to_string(t) +
                      " s leaves no chamber volume";
      return false;
    }
    if (!(pa > 0.0) || !(pb > 0.0)) {
      result.ok = false;
      result.reason = "linearized chamber pressure not positive at t = " + std::to_string(t) + " s";
      return false;
    }
    const double flow = op.fill_gain * std::abs(p.area) * lbm_per_weight;
    const double accel_g = p.accel / g;
    stats.Add(
        {x[0], yt, p.stroke, p.stroke_rate, p.force, p.desired, p.area, flow, accel_g, pa, pb});
    if (t >= options.peak_after) settled.Add({p.stroke, p.force, p.area, flow, accel_g});
    if (options.record_trace) {
      const double row[] = {t,  yt,      x[0],      x[1],   p.stroke, pa,
                            pb, p.force, p.desired, p.area, flow,     accel_g};
      for (size_t c = 0; c < trace.columns.size(); ++c) trace.data[c].push_back(row[c]);
    }
    return true;
  };

  auto rhs = [&](double t, const State& x, State& dxdt) {
    Point p;
    double yt, vt;
    options.input.Evaluate(t, &yt, &vt);
    model.Evaluate(x, yt, vt, &p);
    model.Derivative(x, p, dxdt);
  };
  auto observe = [&](long, double t, const State& x) { return record(t, x); };

  State x{};  // carbody at rest at 0, actuator at its operating point
  if (options.integrator == IntegratorKind::kAdaptive) {
    result.integration = ode::IntegrateAdaptive<kN>(rhs, x, 0.0, options.dt, steps,
                                                    options.adaptive, false, observe);
  } else {
    // dysys-rk4 and rk4: continuous RK4 (nothing to hold in a linear state space).
    result.integration = ode::IntegrateRk4<kN>(rhs, x, 0.0, options.dt, steps, observe);
  }

  FinishSingleMassResult(stats, settled, &result);
  return result;
}

}  // namespace

SingleMassResult SimulateLinearSingleMass(const SingleMassOptions& options) {
  std::string error;
  RAILOPT_CHECK(IsValidLinearSingleMass(options, &error), error);
  const LinearActuator actuator(LinearActuatorOptionsOf(options));
  return actuator.instantaneous_valve() ? Run<1>(options, actuator) : Run<2>(options, actuator);
}

}  // namespace railopt::pneumatic
