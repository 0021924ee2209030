// Fixed-step classic Runge-Kutta 4 in two structures (docs/integrators.md):
//
//  * IntegrateRk4: the plain continuous RK4 of dy/dt = f(t, y); the right-hand
//    side is evaluated afresh at each of the four stages.
//  * IntegrateSampledRk4: the structure of DYSYS, the FORTRAN driver of the 1982
//    thesis (section 4.5b). DYSYS calls the user routine EQSIM with NEWDT != 0 once
//    at the start of every step (the "once-per-step" block: valve area, orifice
//    flows, truck input, areas and volumes are computed there and then HELD), and
//    with NEWDT = 0 at every RK4 stage (the per-stage block that only forms the
//    derivatives from the held quantities and the stage state). The system type
//    provides both blocks:
//        void Sample(double t, const std::array<double, N>& y);   // once per step
//        void Derivative(double t, const std::array<double, N>& y,
//                        std::array<double, N>& dydt);            // every stage
//
// The observer is called after Sample at every step start, i = 0..steps (the
// FORTRAN accumulates its statistics in the once-per-step block, including the
// final call at T = FTIME): bool observer(long i, double t, const State& y);
// returning false stops the integration (Termination::kStoppedByObserver).
// Neither loop allocates.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include <railopt/core/deadline.h>
#include <railopt/ode/integration.h>

namespace railopt::ode {

template <size_t N>
using State = std::array<double, N>;

template <size_t N>
inline bool AllFinite(const State<N>& y) {
  for (double v : y) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// One classic RK4 step with stage function deriv(t, y, dydt).
template <size_t N, class Deriv>
inline void Rk4Step(Deriv& deriv, double t, double dt, State<N>& y) {
  State<N> k1, k2, k3, k4, tmp;
  deriv(t, y, k1);
  for (size_t j = 0; j < N; ++j) tmp[j] = y[j] + 0.5 * dt * k1[j];
  deriv(t + 0.5 * dt, tmp, k2);
  for (size_t j = 0; j < N; ++j) tmp[j] = y[j] + 0.5 * dt * k2[j];
  deriv(t + 0.5 * dt, tmp, k3);
  for (size_t j = 0; j < N; ++j) tmp[j] = y[j] + dt * k3[j];
  deriv(t + dt, tmp, k4);
  for (size_t j = 0; j < N; ++j) {
    y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
  }
}

namespace internal {

template <size_t N, class Step, class Before, class Observer>
IntegrationSummary FixedStepLoop(Step&& step, Before&& before, State<N>& y, double t0, double dt,
                                 long steps, int stages, Observer&& observer) {
  IntegrationSummary summary;
  summary.min_step = dt;
  summary.max_step = dt;
  for (long i = 0;; ++i) {
    core::CheckDeadline();
    // Time from the step index, not by accumulation, so that t_end is exact.
    const double t = t0 + static_cast<double>(i) * dt;
    before(t, y);
    ++summary.samples;
    summary.t_final = t;
    if (!observer(i, t, static_cast<const State<N>&>(y))) {
      summary.termination = Termination::kStoppedByObserver;
      return summary;
    }
    if (i == steps) break;
    step(t, y);
    ++summary.accepted_steps;
    summary.rhs_evaluations += stages;
    if (!AllFinite(y)) {
      summary.termination = Termination::kNonFinite;
      summary.t_final = t + dt;
      summary.message = "state not finite after the step from t = " + std::to_string(t) + " s";
      return summary;
    }
  }
  return summary;
}

}  // namespace internal

// Continuous RK4; rhs(t, y, dydt). `steps` steps of size dt from t0.
template <size_t N, class Rhs, class Observer>
IntegrationSummary IntegrateRk4(Rhs& rhs, State<N>& y, double t0, double dt, long steps,
                                Observer&& observer) {
  return internal::FixedStepLoop<N>(
      [&rhs, dt](double t, State<N>& x) { Rk4Step<N>(rhs, t, dt, x); },
      [](double, const State<N>&) {}, y, t0, dt, steps, 4, observer);
}

// DYSYS-structured RK4: system.Sample() once per step, system.Derivative() at the
// four stages with the sampled quantities held.
template <size_t N, class System, class Observer>
IntegrationSummary IntegrateSampledRk4(System& system, State<N>& y, double t0, double dt,
                                       long steps, Observer&& observer) {
  auto deriv = [&system](double t, const State<N>& x, State<N>& dxdt) {
    system.Derivative(t, x, dxdt);
  };
  return internal::FixedStepLoop<N>(
      [&deriv, dt](double t, State<N>& x) { Rk4Step<N>(deriv, t, dt, x); },
      [&system](double t, const State<N>& x) { system.Sample(t, x); }, y, t0, dt, steps, 4,
      observer);
}

}  // namespace railopt::ode
