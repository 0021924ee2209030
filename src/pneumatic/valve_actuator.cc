#include <railopt/pneumatic/valve_actuator.h>

#include <cmath>
#include <cstddef>
#include <numbers>

#include "force_loop.h"
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/ode/adaptive.h>
#include <railopt/ode/rk4.h>

namespace railopt::pneumatic {

bool ValveActuatorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(polytropic_n >= 1.0 && polytropic_n <= 1.4))
    return fail("polytropic n must be in [1, 1.4]");
  if (!(initial_pressure > 0.0)) return fail("initial pressure must be > 0");
  if (!(kf >= 0.0)) return fail("kf must be >= 0");
  if (!std::isfinite(desired_force) || !std::isfinite(stroke_velocity))
    return fail("force and stroke amplitudes must be finite");
  if (!(desired_frequency >= 0.0) || !(stroke_frequency > 0.0)) return fail("bad frequency");
  if (!(duration > 0.0) || !(dt > 0.0) || dt > duration) return fail("need 0 < dt <= duration");
  if (!(rise_fraction > 0.0 && rise_fraction < 1.0)) return fail("rise fraction in (0, 1)");
  std::string sub;
  if (!geometry.IsValid(&sub) || !gas.IsValid(&sub) || !supply.IsValid(&sub) ||
      !valve.IsValid(&sub))
    return fail(sub);
  if (integrator == IntegratorKind::kAdaptive && !adaptive.IsValid(&sub)) return fail(sub);
  return true;
}

namespace {

// States: y_ac, P_a, P_b (N = 3), and with the spool's first-order response
// (ValveOptions::SpoolLagged, valve.bandwidth_hz > 0) the spool area s (N = 4,
// index kValveSpool). The instantaneous valve keeps the 3-state system and its numerics.
constexpr std::size_t kValveSpool = internal::ForceLoop<1, true>::kSpool;

struct ValveHeld {
  double vac = 0, desired = 0, force = 0;
  ActuatorState geo{};
  ValveFlows flows;
  double command = 0;  // N = 4: the spool's area command k_f e (in^2, before the clamp)
};

template <std::size_t N>
class ValveActuator {
 public:
  static_assert(N == 3 || N == 4);
  static constexpr bool kLagged = N == 4;  // spool first-order response
  using State = ode::State<N>;

  explicit ValveActuator(const ValveActuatorOptions& o) : o_(o), loop_(o) {
    const double pi = o.fortran_pi ? 3.14 : std::numbers::pi;
    wd_ = 2.0 * pi * o.desired_frequency;
    ws_ = 2.0 * pi * o.stroke_frequency;
  }

  void Compute(double t, const State& y, bool update_valve, ValveHeld* h) {
    h->vac = o_.stroke_velocity * std::cos(ws_ * t);
    h->desired = o_.failure == Failure::kZeroCommand ? 0.0 : o_.desired_force * std::cos(wd_ * t);
    h->geo = loop_.actuator().At(y[0]);
    h->force = Actuator::Force(h->geo, y[1], y[2]);
    h->flows = loop_.Flows(t, y, h->desired, h->force, update_valve, &h->command);
  }

  void Derivative(const ValveHeld& h, const State& y, State& dydt) const {
    const double n = o_.polytropic_n;
    const double head = loop_.head();
    const double avo = loop_.actuator().avo();
    dydt[0] = h.vac;
    dydt[1] = ChamberPressureRate(n, head, y[1], h.geo.volume_a, h.flows.w_a, avo * h.vac);
    dydt[2] = ChamberPressureRate(n, head, y[2], h.geo.volume_b, h.flows.w_b, -avo * h.vac);
    // The spool's response to the held command, at the stage's s.
    if constexpr (kLagged) dydt[kValveSpool] = loop_.SpoolRate(h.command, y);
  }
  const Actuator& actuator() const { return loop_.actuator(); }

 private:
  const ValveActuatorOptions& o_;
  internal::ForceLoop<1, kLagged> loop_;  // P_a, P_b at y[1], y[2]
  double wd_ = 0, ws_ = 0;
};

template <std::size_t N>
class ValveSampledAdapter {
 public:
  using State = ode::State<N>;
  explicit ValveSampledAdapter(ValveActuator<N>* model) : model_(model) {}
  void Sample(double t, const State& y) { model_->Compute(t, y, true, &held_); }
  void Derivative(double, const State& y, State& dydt) const { model_->Derivative(held_, y, dydt); }
  const ValveHeld& held() const { return held_; }

 private:
  ValveActuator<N>* model_;
  ValveHeld held_;
};

// The run with N states (3, or 4 with the spool's first-order response).
template <std::size_t N>
ValveActuatorResult Simulate(const ValveActuatorOptions& options) {
  using State = ode::State<N>;
  ValveActuatorResult result;
  ValveActuator<N> model(options);
  const double lbm_per_weight = units::kStandardGravity / options.gas.g;
  const long steps = std::lround(options.duration / options.dt);
  const double threshold = options.rise_fraction * options.desired_force;
  double prev_t = 0.0, prev_force = 0.0;
  if (options.record_trace) {
    result.trace.columns = {"time_s",   "stroke_in",        "pressure_a_psia", "pressure_b_psia",
                            "force_lb", "desired_force_lb", "aeff_in2",        "supply_flow_lbm_s"};
    result.trace.data.assign(result.trace.columns.size(), {});
  }
  auto record = [&](double t, const State& y, const ValveHeld& h) -> bool {
    if (std::abs(y[0]) >= model.actuator().StrokeLimit()) {
      result.ok = false;
      result.infeasible = true;
      result.reason = "stroke leaves no chamber volume";
      return false;
    }
    if (!(y[1] > 0.0) || !(y[2] > 0.0)) {
      result.ok = false;
      result.reason = "chamber pressure not positive at t = " + std::to_string(t) + " s";
      return false;
    }
    result.force.Add(h.force);
    result.area.Add(h.flows.area);
    result.supply_flow.Add(h.flows.supply * lbm_per_weight);
    result.stroke.Add(y[0]);
    result.stroke_velocity.Add(h.vac);
    result.final_force = h.force;
    if (result.rise_time < 0.0 && options.desired_force != 0.0 &&
        (threshold > 0.0 ? h.force >= threshold : h.force <= threshold)) {
      // Linear interpolation between the samples that bracket the crossing.
      const double span = h.force - prev_force;
      result.rise_time = span != 0.0 ? prev_t + (threshold - prev_force) / span * (t - prev_t) : t;
    }
    prev_t = t;
    prev_force = h.force;
    if (options.record_trace) {
      const double row[] = {t,       y[0],      y[1],         y[2],
                            h.force, h.desired, h.flows.area, h.flows.supply * lbm_per_weight};
      for (size_t c = 0; c < result.trace.columns.size(); ++c)
        result.trace.data[c].push_back(row[c]);
    }
    return true;
  };
  State y{};  // y_ac = 0 (and the spool area s(0) = 0)
  y[1] = y[2] = options.initial_pressure;
  if (options.integrator == IntegratorKind::kDysysRk4) {
    ValveSampledAdapter<N> adapter(&model);
    result.integration = ode::IntegrateSampledRk4<N>(
        adapter, y, 0.0, options.dt, steps,
        [&](long, double t, const State& x) { return record(t, x, adapter.held()); });
  } else {
    ValveHeld stage;
    auto rhs = [&](double t, const State& x, State& dxdt) {
      model.Compute(t, x, false, &stage);
      model.Derivative(stage, x, dxdt);
    };
    auto observe = [&](long, double t, const State& x) {
      ValveHeld h;
      model.Compute(t, x, true, &h);
      return record(t, x, h);
    };
    if (options.integrator == IntegratorKind::kRk4) {
      result.integration = ode::IntegrateRk4<N>(rhs, y, 0.0, options.dt, steps, observe);
    } else {
      result.integration =
          ode::IntegrateAdaptive<N>(rhs, y, 0.0, options.dt, steps, options.adaptive,
                                    options.valve.kind == ValveKind::kBangBang, observe);
    }
  }
  if (result.ok && !result.integration.ok()) {
    result.ok = false;
    result.reason = std::string("integrator: ") + result.integration.BriefReport();
  }
  return result;
}

}  // namespace

ValveActuatorResult SimulateValveActuator(const ValveActuatorOptions& options) {
  std::string error;
  RAILOPT_CHECK(options.IsValid(&error), error);
  if (options.valve.SpoolLagged()) return Simulate<4>(options);
  return Simulate<3>(options);
}

}  // namespace railopt::pneumatic
