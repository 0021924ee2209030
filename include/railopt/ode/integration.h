// Shared types of the integrators: options of the error-controlled integrator and
// the statistics every integrator returns. A failure (step size underflow, too
// many steps, a NaN) is a Termination value, never an exception: the model turns
// it into an EvaluationStatus (tier 3 errors, core/error.h).
#pragma once

#include <string>

namespace railopt::ode {

enum class Termination {
  kSuccess,            // reached the end time
  kMaxSteps,           // more than AdaptiveOptions::max_steps step attempts
  kStepSizeUnderflow,  // the controller asked for a step below AdaptiveOptions::min_dt
  kNonFinite,          // a state or derivative became NaN or infinite
  kStoppedByObserver,  // the observer asked to stop (e.g. an infeasible state)
};
const char* ToString(Termination termination);

// Statistics of one integration (cf. Ceres' Solver::Summary).
struct IntegrationSummary {
  Termination termination = Termination::kSuccess;
  long accepted_steps = 0;   // steps taken (fixed-step: every step)
  long rejected_steps = 0;   // steps the error controller rejected (adaptive only)
  long rhs_evaluations = 0;  // calls of the per-stage derivative
  long samples = 0;          // observer calls
  double t_final = 0.0;      // time reached, s
  double min_step = 0.0;     // smallest accepted step, s
  double max_step = 0.0;     // largest accepted step, s
  std::string message;       // why it stopped, when not kSuccess

  bool ok() const { return termination == Termination::kSuccess; }
  // One line: "success: 812 steps (14 rejected), 4955 rhs, t = 6.3 s".
  std::string BriefReport() const;
};

// Options of the error-controlled integrator (IntegrateAdaptive).
struct AdaptiveOptions {
  // Relative tolerance per state, (0, 1). Dormand-Prince local error test
  // |err_i| <= atol + rtol * (|x_i| + dt |dx_i/dt|), as in Boost.Odeint.
  double rtol = 1.0e-6;
  // Absolute tolerance per state (> 0), in the state's own unit (in, in/s, psi).
  double atol = 1.0e-8;
  // First trial step, s (> 0); the controller adapts it at once.
  double initial_dt = 1.0e-4;
  // Smallest step the controller may ask for before kStepSizeUnderflow, s (> 0).
  double min_dt = 1.0e-12;
  // Largest step, s; 0 = no limit.
  double max_dt = 0.0;
  // Step attempts (accepted + rejected) before kMaxSteps, >= 1.
  long max_steps = 2000000;

  bool IsValid(std::string* error) const;
};

}  // namespace railopt::ode
