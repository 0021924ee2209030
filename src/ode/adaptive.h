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
#include <type_traits>
#include <utility>

#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>

#include <railopt/core/deadline.h>
#include <railopt/ode/integration.h>
#include <railopt/ode/rk4.h>

namespace railopt::ode {
namespace detail {

namespace odeint = boost::numeric::odeint;

// One run of IntegrateAdaptive: the controlled Dormand-Prince stepper, the
// states of the step being taken and the run's counters.
template <size_t N, class Rhs, class Observer>
class AdaptiveRun {
 public:
  AdaptiveRun(Rhs& rhs, State<N>& y, double t0, double sample_dt, long samples,
              const AdaptiveOptions& options, bool stop_at_samples, Observer& observer)
      : rhs_(rhs),
        y_(y),
        t0_(t0),
        sample_dt_(sample_dt),
        samples_(samples),
        options_(options),
        stop_at_samples_(stop_at_samples),
        observer_(observer),
        controlled_(Checker(options.atol, options.rtol), Adjuster(options.max_dt), Stepper()) {
    summary_.min_step = std::numeric_limits<double>::infinity();
  }

  IntegrationSummary Run() {
    const double t_end = SampleTime(samples_);
    auto sys = [this](const State<N>& x, State<N>& dxdt, double t) { Derivative(x, dxdt, t); };
    double t = t0_;
    ++summary_.samples;
    if (!observer_(0, t0_, y_)) return Finish(Termination::kStoppedByObserver, t0_, "");
    Derivative(y_, dxdt_, t);
    double dt = options_.initial_dt;
    long attempts = 0;
    while (next_ <= samples_) {
      core::CheckDeadline();
      const double target = stop_at_samples_ ? SampleTime(next_) : t_end;
      double trial = std::min(dt, target - t);
      const bool truncated = trial < dt;
      double t_old = t;
      odeint::controlled_step_result result =
          controlled_.try_step(sys, y_, dxdt_, t, x_new_, dxdt_new_, trial);
      ++attempts;
      if (result == odeint::fail) {
        ++summary_.rejected_steps;
        dt = trial;
        if (!std::isfinite(dt) || dt < options_.min_dt) {
          return Finish(Termination::kStepSizeUnderflow, t,
                        "step " + std::to_string(dt) + " s at t = " + std::to_string(t) + " s");
        }
      } else {
        const double taken = t - t_old;
        ++summary_.accepted_steps;
        summary_.min_step = std::min(summary_.min_step, taken);
        summary_.max_step = std::max(summary_.max_step, taken);
        if (!AllFinite(x_new_) || !AllFinite(dxdt_new_)) {
          return Finish(Termination::kNonFinite, t,
                        "state not finite after the step to t = " + std::to_string(t) + " s");
        }
        // Keep the controller's proposal unless the step was cut to hit a target.
        dt = truncated ? std::max(dt, trial) : trial;
        double stop_t = t;
        if (!(stop_at_samples_ ? SampleAtStepEnd(target, &t, &stop_t)
                               : SampleDenseOutput(t_old, t, &stop_t)))
          return Finish(Termination::kStoppedByObserver, stop_t, "");
      }
      if (attempts >= options_.max_steps && next_ <= samples_) {
        return Finish(
            Termination::kMaxSteps, t,
            std::to_string(attempts) + " step attempts before t = " + std::to_string(t_end) + " s");
      }
    }
    return Finish(Termination::kSuccess, t, "");
  }

 private:
  using Stepper = odeint::runge_kutta_dopri5<State<N>>;
  using Controlled = odeint::controlled_runge_kutta<Stepper>;
  using Checker = typename Controlled::error_checker_type;
  using Adjuster = typename Controlled::step_adjuster_type;

  double SampleTime(long i) const { return t0_ + static_cast<double>(i) * sample_dt_; }

  void Derivative(const State<N>& x, State<N>& dxdt, double t) {
    ++summary_.rhs_evaluations;
    rhs_(t, x, dxdt);
  }

  // stop_at_samples: the accepted step ends at the target sample time (to
  // rounding): the observer sees it there, and the derivative is evaluated
  // again, the observer may have switched discrete state. False when the
  // observer stopped the run (at *stop_t).
  bool SampleAtStepEnd(double target, double* t, double* stop_t) {
    y_ = x_new_;
    dxdt_ = dxdt_new_;
    if (*t >= target - 1.0e-12 * std::max(1.0, std::abs(target))) {
      *t = target;
      ++summary_.samples;
      *stop_t = *t;
      if (!observer_(next_, *t, y_)) return false;
      ++next_;
      Derivative(y_, dxdt_, *t);
    }
    return true;
  }

  // Free steps: the observer at each sample time up to t, from the 4th-order
  // dense output of the step from t_old (the last sample: the step's end
  // state). False when the observer stopped the run (at *stop_t).
  bool SampleDenseOutput(double t_old, double t, double* stop_t) {
    while (next_ <= samples_ && SampleTime(next_) <= t + 1.0e-12 * std::max(1.0, std::abs(t))) {
      const double ts = std::min(SampleTime(next_), t);
      controlled_.stepper().calc_state(ts, x_sample_, y_, dxdt_, t_old, x_new_, dxdt_new_, t);
      if (next_ == samples_) x_sample_ = x_new_;
      ++summary_.samples;
      if (!observer_(next_, ts, x_sample_)) {
        *stop_t = ts;
        return false;
      }
      ++next_;
    }
    y_ = x_new_;
    dxdt_ = dxdt_new_;
    return true;
  }

  IntegrationSummary Finish(Termination termination, double t, std::string message) {
    summary_.termination = termination;
    summary_.t_final = t;
    summary_.message = std::move(message);
    if (summary_.accepted_steps == 0) summary_.min_step = 0.0;
    return summary_;
  }

  Rhs& rhs_;
  State<N>& y_;
  const double t0_, sample_dt_;
  const long samples_;
  const AdaptiveOptions& options_;
  const bool stop_at_samples_;
  Observer& observer_;
  Controlled controlled_;
  IntegrationSummary summary_;
  State<N> dxdt_, x_new_, dxdt_new_, x_sample_;
  long next_ = 1;  // index of the next sample
};

}  // namespace detail

template <size_t N, class Rhs, class Observer>
IntegrationSummary IntegrateAdaptive(Rhs& rhs, State<N>& y, double t0, double sample_dt,
                                     long samples, const AdaptiveOptions& options,
                                     bool stop_at_samples, Observer&& observer) {
  return detail::AdaptiveRun<N, Rhs, std::remove_reference_t<Observer>>(
             rhs, y, t0, sample_dt, samples, options, stop_at_samples, observer)
      .Run();
}

}  // namespace railopt::ode
