// Error-controlled integration with Boost.Odeint's Dormand-Prince 5(4) controlled
// stepper (runge_kutta_dopri5 in controlled_runge_kutta, FSAL). The loop is ours so
// that accepted/rejected steps and RHS calls are counted and every failure is a
// Termination, never an exception.
//
// The observer is called at the sample times t0 + i*sample_dt, i = 0..samples:
//   bool observer(long i, double t, State& y)   (false stops the run)
// Two modes:
//  * stop_at_samples = false: steps are free and sample states come from
//    Dormand-Prince's 4th-order dense output (calc_state) - for smooth systems.
//  * stop_at_samples = true: steps end exactly at the sample times, and the
//    observer may change discrete state the right-hand side reads (a sampled
//    controller such as the bang-bang valve); the derivative is re-evaluated
//    after every sample, so no step straddles a discontinuity the observer made.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include <railopt/core/deadline.h>
#include <railopt/ode/integration.h>
#include <railopt/ode/rk4.h>

namespace railopt::ode {

namespace detail {

namespace odeint = boost::numeric::odeint;

template <size_t N>
using ControlledDopri5 = odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State<N>>>;

// The controlled Dormand-Prince 5(4) stepper of the options' tolerances and
// largest step.
template <size_t N>
ControlledDopri5<N> MakeControlledDopri5(const AdaptiveOptions& options) {
  using Controlled = ControlledDopri5<N>;
  using Checker = typename Controlled::error_checker_type;
  using Adjuster = typename Controlled::step_adjuster_type;
  return Controlled(Checker(options.atol, options.rtol), Adjuster(options.max_dt),
                    typename Controlled::stepper_type());
}

// The summary of a run that ends at t.
inline IntegrationSummary Finished(IntegrationSummary* summary, Termination termination, double t,
                                   std::string message) {
  summary->termination = termination;
  summary->t_final = t;
  summary->message = std::move(message);
  if (summary->accepted_steps == 0) summary->min_step = 0.0;
  return *summary;
}

// An accepted step of `taken` seconds in the step statistics.
inline void CountAcceptedStep(double taken, IntegrationSummary* summary) {
  ++summary->accepted_steps;
  summary->min_step = std::min(summary->min_step, taken);
  summary->max_step = std::max(summary->max_step, taken);
}

}  // namespace detail

template <size_t N, class Rhs, class Observer>
IntegrationSummary IntegrateAdaptive(Rhs& rhs, State<N>& y, double t0, double sample_dt,
                                     long samples, const AdaptiveOptions& options,
                                     bool stop_at_samples, Observer&& observer) {
  IntegrationSummary summary;
  summary.min_step = std::numeric_limits<double>::infinity();
  auto sys = [&rhs, &summary](const State<N>& x, State<N>& dxdt, double t) {
    ++summary.rhs_evaluations;
    rhs(t, x, dxdt);
  };
  detail::ControlledDopri5<N> controlled = detail::MakeControlledDopri5<N>(options);
  auto sample_time = [&](long i) { return t0 + static_cast<double>(i) * sample_dt; };
  const double t_end = sample_time(samples);
  auto finish = [&summary](Termination termination, double t, std::string message) {
    return detail::Finished(&summary, termination, t, std::move(message));
  };

  double t = t0;
  ++summary.samples;
  if (!observer(0, t0, y)) return finish(Termination::kStoppedByObserver, t0, "");
  State<N> dxdt, x_new, dxdt_new, x_sample;
  sys(y, dxdt, t);
  double dt = options.initial_dt;
  long next = 1;  // index of the next sample
  long attempts = 0;
  while (next <= samples) {
    core::CheckDeadline();
    const double target = stop_at_samples ? sample_time(next) : t_end;
    double trial = std::min(dt, target - t);
    const bool truncated = trial < dt;
    double t_old = t;
    detail::odeint::controlled_step_result result =
        controlled.try_step(sys, y, dxdt, t, x_new, dxdt_new, trial);
    ++attempts;
    if (result == detail::odeint::fail) {
      ++summary.rejected_steps;
      dt = trial;
      if (!std::isfinite(dt) || dt < options.min_dt) {
        return finish(Termination::kStepSizeUnderflow, t,
                      "step " + std::to_string(dt) + " s at t = " + std::to_string(t) + " s");
      }
    } else {
      detail::CountAcceptedStep(t - t_old, &summary);
      if (!AllFinite(x_new) || !AllFinite(dxdt_new)) {
        return finish(Termination::kNonFinite, t,
                      "state not finite after the step to t = " + std::to_string(t) + " s");
      }
      // Keep the controller's proposal unless the step was cut to hit a target.
      dt = truncated ? std::max(dt, trial) : trial;
      if (stop_at_samples) {
        y = x_new;
        dxdt = dxdt_new;
        if (t >= target - 1.0e-12 * std::max(1.0, std::abs(target))) {
          t = target;
          ++summary.samples;
          if (!observer(next, t, y)) return finish(Termination::kStoppedByObserver, t, "");
          ++next;
          sys(y, dxdt, t);  // the observer may have switched discrete state
        }
      } else {
        while (next <= samples && sample_time(next) <= t + 1.0e-12 * std::max(1.0, std::abs(t))) {
          const double ts = std::min(sample_time(next), t);
          controlled.stepper().calc_state(ts, x_sample, y, dxdt, t_old, x_new, dxdt_new, t);
          if (next == samples) x_sample = x_new;
          ++summary.samples;
          if (!observer(next, ts, x_sample)) return finish(Termination::kStoppedByObserver, ts, "");
          ++next;
        }
        y = x_new;
        dxdt = dxdt_new;
      }
    }
    if (attempts >= options.max_steps && next <= samples) {
      return finish(
          Termination::kMaxSteps, t,
          std::to_string(attempts) + " step attempts before t = " + std::to_string(t_end) + " s");
    }
  }
  return finish(Termination::kSuccess, t, "");
}

}  // namespace railopt::ode
