#include <railopt/pneumatic/single_mass.h>

#include <cmath>
#include <cstddef>
#include <iterator>
#include <optional>

#include "force_loop.h"
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/ode/adaptive.h>
#include <railopt/ode/rk4.h>

namespace railopt::pneumatic {

bool SingleMassOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(mass > 0.0)) return fail("mass must be > 0");
  if (!(stiffness >= 0.0) || !(damping >= 0.0)) return fail("k_sy and c_sy must be >= 0");
  if (!std::isfinite(cv) || !std::isfinite(ca)) return fail("cv and ca must be finite");
  if (mode == ActuatorMode::kIdeal && std::abs(1.0 - ca / mass) < 1.0e-9)
    return fail("ideal actuator: ca equal to the mass makes the force loop singular");
  if (!(kf >= 0.0)) return fail("kf must be >= 0");
  if (!(polytropic_n >= 1.0 && polytropic_n <= 1.4))
    return fail("polytropic n must be in [1, 1.4]");
  if (!(initial_pressure > 0.0)) return fail("initial pressure must be > 0");
  if (!(duration > 0.0) || !(dt > 0.0) || dt > duration) return fail("need 0 < dt <= duration");
  if (!(peak_after >= 0.0) || peak_after >= duration)
    return fail("need 0 <= peak_after < duration");
  std::string sub;
  if (!geometry.IsValid(&sub)) return fail(sub);
  if (!gas.IsValid(&sub)) return fail(sub);
  if (!supply.IsValid(&sub)) return fail(sub);
  if (!valve.IsValid(&sub)) return fail(sub);
  if (integrator == IntegratorKind::kAdaptive && !adaptive.IsValid(&sub)) return fail(sub);
  return true;
}

namespace {

// States: y_c, v_c, P_a, P_b (N = 4), and with the spool's first-order response
// (ValveOptions::SpoolLagged, valve.bandwidth_hz > 0) the spool area s (N = 5,
// index kSpool). The instantaneous valve keeps the 4-state system, its code and
// its numerics: the spool state is compiled in only for N = 5.
constexpr std::size_t kSpool = internal::ForceLoop<2, true>::kSpool;

// Everything the once-per-step block of AIRMASS.FOR computes (its block 20).
struct Held {
  double yt = 0, vt = 0;          // truck input
  ActuatorState geo{};            // areas, volumes
  double force = 0, desired = 0;  // actual and desired actuator force
  double accel = 0;               // carbody acceleration
  ValveFlows flows;               // valve area and flows
  // Eq 4.4.8 and the force, factored once per step so that the per-stage block
  // is a short chain (the run is latency-bound: four dependent stages a step):
  // dP_a/dt = source_a - (bulk_a P_a) v_rel with source_a = n/V_a H W_a and
  // bulk_a = n/V_a A_vo; likewise b with the opposite sign of v_rel; the force
  // per unit mass is P_a area_a/M - P_b area_b/M.
  double source_a = 0, source_b = 0, bulk_a = 0, bulk_b = 0;
  double area_a_per_mass = 0, area_b_per_mass = 0;
  double command = 0;  // N = 5: the spool's area command k_f e (in^2, before the clamp)
};

template <std::size_t N>
class SingleMass {
 public:
  static_assert(N == 4 || N == 5);
  static constexpr bool kLagged = N == 5;  // spool first-order response
  using State = ode::State<N>;

  explicit SingleMass(const SingleMassOptions& o)
      : o_(o),
        loop_(o),
        a_(o.stiffness / o.mass),
        b_(o.damping / o.mass),
        inv_mass_(1.0 / o.mass) {}

  // Computes the held quantities at (t, y) with the truck input (yt, vt). The
  // bang-bang valve state advances only when `update_valve` (controller samples).
  void Compute(double t, const State& y, double yt, double vt, bool update_valve, Held* h) {
    h->yt = yt;
    h->vt = vt;
    const double stroke = y[0] - yt;
    const double a0 = a_ * (yt - y[0]) + b_ * (vt - y[1]);  // passive part of the accel
    switch (o_.mode) {
      case ActuatorMode::kPassive:
        h->geo = {0, 0, 1, 1};
        h->force = h->desired = 0.0;
        h->flows = ValveFlows();
        break;
      case ActuatorMode::kIdeal: {
        // F = cv v + ca (a0 + F/M) solved for F: the accelerometer sees the force.
        h->geo = {0, 0, 1, 1};
        const double command = o_.failure == Failure::kZeroCommand ? 0.0 : 1.0;
        h->force = command * (o_.cv * y[1] + o_.ca * a0) / (1.0 - o_.ca / o_.mass);
        h->desired = h->force;
        h->flows = ValveFlows();
        break;
      }
      case ActuatorMode::kPneumatic: {
        h->geo = loop_.actuator().At(stroke);
        h->force = Actuator::Force(h->geo, y[2], y[3]);  // eq 4.4.1
        const double accel = a0 + h->force / o_.mass;
        h->desired = o_.failure == Failure::kZeroCommand ? 0.0 : o_.cv * y[1] + o_.ca * accel;
        h->flows = loop_.Flows(t, y, h->desired, h->force, update_valve, &h->command);
        const double gain_a = o_.polytropic_n / h->geo.volume_a;  // n/V of eq 4.4.8
        const double gain_b = o_.polytropic_n / h->geo.volume_b;
        h->source_a = gain_a * loop_.head() * h->flows.w_a;
        h->source_b = gain_b * loop_.head() * h->flows.w_b;
        h->bulk_a = gain_a * loop_.actuator().avo();
        h->bulk_b = gain_b * loop_.actuator().avo();
        h->area_a_per_mass = h->geo.area_a * inv_mass_;
        h->area_b_per_mass = h->geo.area_b * inv_mass_;
        break;
      }
    }
    h->accel = a0 + h->force * inv_mass_;
  }

  // The per-stage block (AIRMASS.FOR's block 35) with held inputs.
  void Derivative(const Held& h, const State& y, State& dydt) const {
    dydt[0] = y[1];
    const double vrel = y[1] - h.vt;
    if (o_.mode == ActuatorMode::kPneumatic) {
      dydt[1] = (a_ * (h.yt - y[0]) + b_ * (h.vt - y[1])) +
                (y[2] * h.area_a_per_mass - y[3] * h.area_b_per_mass);
      // eq 4.4.8 in AIRMASS.FOR's form k/Va (H Wa - Pa Avo (Vc - Vt)), factored.
      dydt[2] = h.source_a - (h.bulk_a * y[2]) * vrel;
      dydt[3] = h.source_b + (h.bulk_b * y[3]) * vrel;
      // The spool's response to the held command, at the stage's s.
      if constexpr (kLagged) dydt[kSpool] = loop_.SpoolRate(h.command, y);
    } else {
      dydt[1] = a_ * (h.yt - y[0]) + b_ * (h.vt - y[1]) + h.force * inv_mass_;
      dydt[2] = 0.0;
      dydt[3] = 0.0;
      if constexpr (kLagged) dydt[kSpool] = 0.0;
    }
  }

  const SingleMassOptions& options() const { return o_; }
  const Actuator& actuator() const { return loop_.actuator(); }

 private:
  const SingleMassOptions& o_;
  internal::ForceLoop<2, kLagged> loop_;  // P_a, P_b at y[2], y[3]
  double a_, b_, inv_mass_;
};

// DYSYS adapter: Sample = block 20 (held), Derivative = block 35.
template <std::size_t N>
class SampledAdapter {
 public:
  using State = ode::State<N>;
  SampledAdapter(SingleMass<N>* model, TruckInputGrid* grid, double dt)
      : model_(model), grid_(grid), dt_(dt) {}
  void Sample(double t, const State& y) {
    double yt, vt;
    grid_->At(index_++, &yt, &vt);
    model_->Compute(t, y, yt, vt, /*update_valve=*/true, &held_);
  }
  void Derivative(double, const State& y, State& dydt) const { model_->Derivative(held_, y, dydt); }
  const Held& held() const { return held_; }
  double dt() const { return dt_; }

 private:
  SingleMass<N>* model_;
  TruckInputGrid* grid_;
  double dt_;
  long index_ = 0;
  Held held_;
};

// The run of the N-state model from y by options.integrator: AIRMASS.FOR's
// DYSYS RK4 with the once-per-step block held, or the continuous model under
// RK4 or the adaptive integrator. Every sample goes through
// `record(t, y, held)` (false stops the run).
template <std::size_t N, class Record>
ode::IntegrationSummary IntegrateSingleMass(const SingleMassOptions& options, SingleMass<N>& model,
                                            long steps, Record& record, ode::State<N>* y) {
  using State = ode::State<N>;
  switch (options.integrator) {
    case IntegratorKind::kDysysRk4: {
      TruckInputGrid grid(options.input, 0.0, options.dt);
      SampledAdapter<N> adapter(&model, &grid, options.dt);
      return ode::IntegrateSampledRk4<N>(
          adapter, *y, 0.0, options.dt, steps,
          [&](long, double t, const State& x) { return record(t, x, adapter.held()); });
    }
    case IntegratorKind::kRk4:
    case IntegratorKind::kAdaptive:
      break;
  }
  // Continuous model: everything, valve included, is recomputed at each stage;
  // the bang-bang state advances only at the samples (a digital controller).
  Held stage;
  auto rhs = [&](double t, const State& x, State& dxdt) {
    double yt, vt;
    options.input.Evaluate(t, &yt, &vt);
    model.Compute(t, x, yt, vt, /*update_valve=*/false, &stage);
    model.Derivative(stage, x, dxdt);
  };
  auto observe = [&](long, double t, const State& x) {
    Held h;
    double yt, vt;
    options.input.Evaluate(t, &yt, &vt);
    model.Compute(t, x, yt, vt, /*update_valve=*/true, &h);
    return record(t, x, h);
  };
  if (options.integrator == IntegratorKind::kRk4)
    return ode::IntegrateRk4<N>(rhs, *y, 0.0, options.dt, steps, observe);
  const bool discrete =
      options.mode == ActuatorMode::kPneumatic && options.valve.kind == ValveKind::kBangBang;
  return ode::IntegrateAdaptive<N>(rhs, *y, 0.0, options.dt, steps, options.adaptive, discrete,
                                   observe);
}

// The run with N states (4, or 5 with the spool's first-order response).
template <std::size_t N>
SingleMassResult Simulate(const SingleMassOptions& options) {
  using State = ode::State<N>;
  SingleMassResult result;
  SingleMass<N> model(options);
  const double g = options.gas.g;
  const double lbm_per_weight = units::kStandardGravity / g;  // lbf/s of weight -> lbm/s
  const long steps = std::lround(options.duration / options.dt);
  const double stroke_limit = model.actuator().StrokeLimit();

  Trace& trace = result.trace;
  if (options.record_trace) StartSingleMassTrace(steps, &trace);

  // Statistics of one sample from the held (block-20) quantities, as AIRMASS.FOR.
  // Fed as blocks (one count, vectorized update), unpacked into `result` at the end.
  RunningStatsBlock<11> stats;  // the order of the unpacking below
  PeakBlock<5> settled;
  auto record = [&](double t, const State& y, const Held& h) -> bool {
    const double stroke = y[0] - h.yt;
    if (options.mode == ActuatorMode::kPneumatic) {
      if (std::abs(stroke) >= stroke_limit) {
        result.ok = false;
        result.infeasible = true;
        result.reason = "stroke " + std::to_string(stroke) + " in at t = " + std::to_string(t) +
                        " s leaves no chamber volume";
        return false;
      }
      if (!(y[2] > 0.0) || !(y[3] > 0.0)) {
        result.ok = false;
        result.reason = "chamber pressure not positive at t = " + std::to_string(t) + " s";
        return false;
      }
    }
    const double flow = h.flows.supply * lbm_per_weight;
    const double accel_g = h.accel / g;
    stats.Add({y[0], h.yt, stroke, y[1] - h.vt, h.force, h.desired, h.flows.area, flow, accel_g,
               y[2], y[3]});
    if (t >= options.peak_after) settled.Add({stroke, h.force, h.flows.area, flow, accel_g});
    if (options.record_trace) {
      const double row[] = {t,
                            h.yt,
                            y[0],
                            y[1],
                            stroke,
                            y[2],
                            y[3],
                            h.force,
                            h.desired,
                            h.flows.area,
                            h.flows.supply * lbm_per_weight,
                            h.accel / g};
      for (size_t c = 0; c < trace.columns.size(); ++c) trace.data[c].push_back(row[c]);
    }
    return true;
  };

  State y{};  // y_c = v_c = 0 (and the spool area s(0) = 0)
  y[2] = y[3] = options.initial_pressure;
  result.integration = IntegrateSingleMass<N>(options, model, steps, record, &y);
  FinishSingleMassResult(stats, settled, &result);
  return result;
}

}  // namespace

void StartSingleMassTrace(long steps, Trace* trace) {
  trace->columns = {"time_s",
                    "truck_displacement_in",
                    "carbody_displacement_in",
                    "carbody_velocity_in_s",
                    "stroke_in",
                    "pressure_a_psia",
                    "pressure_b_psia",
                    "force_lb",
                    "desired_force_lb",
                    "aeff_in2",
                    "supply_flow_lbm_s",
                    "accel_g"};
  trace->data.assign(trace->columns.size(), {});
  for (auto& column : trace->data) column.reserve(static_cast<size_t>(steps + 1));
}

void FinishSingleMassResult(const RunningStatsBlock<11>& stats, const PeakBlock<5>& settled,
                            SingleMassResult* result) {
  RunningStats* const columns[] = {&result->carbody_displacement,
                                   &result->truck_displacement,
                                   &result->stroke,
                                   &result->stroke_velocity,
                                   &result->force,
                                   &result->desired_force,
                                   &result->area,
                                   &result->supply_flow,
                                   &result->accel,
                                   &result->pressure_a,
                                   &result->pressure_b};
  for (std::size_t j = 0; j < std::size(columns); ++j) *columns[j] = stats.Column(j);
  PeakTracker* const peaks[] = {&result->settled_stroke, &result->settled_force,
                                &result->settled_area, &result->settled_flow,
                                &result->settled_accel};
  for (std::size_t j = 0; j < std::size(peaks); ++j)
    *peaks[j] = PeakTracker::FromPeak(settled.PeakAbs(j));
  if (result->ok && !result->integration.ok()) {
    result->ok = false;
    result->reason = std::string("integrator: ") + result->integration.BriefReport();
  }
}

SingleMassResult SimulateSingleMass(const SingleMassOptions& options) {
  std::string error;
  RAILOPT_CHECK(options.IsValid(&error), error);
  if (options.mode == ActuatorMode::kPneumatic && options.valve.SpoolLagged())
    return Simulate<5>(options);
  return Simulate<4>(options);
}

}  // namespace railopt::pneumatic
