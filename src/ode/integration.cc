#include <railopt/ode/integration.h>

#include <cmath>
#include <sstream>

namespace railopt::ode {

const char* ToString(Termination termination) {
  switch (termination) {
    case Termination::kSuccess:
      return "success";
    case Termination::kMaxSteps:
      return "too many steps";
    case Termination::kStepSizeUnderflow:
      return "step size underflow";
    case Termination::kNonFinite:
      return "non-finite state";
    case Termination::kStoppedByObserver:
      return "stopped by observer";
  }
  return "unknown";
}

std::string IntegrationSummary::BriefReport() const {
  std::ostringstream out;
  out << ToString(termination) << ": " << accepted_steps << " steps";
  if (rejected_steps > 0) out << " (" << rejected_steps << " rejected)";
  out << ", " << rhs_evaluations << " rhs, t = " << t_final << " s";
  if (!message.empty()) out << " (" << message << ")";
  return out.str();
}

bool AdaptiveOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error != nullptr) *error = what;
    return false;
  };
  if (!(rtol > 0.0 && rtol < 1.0)) return fail("rtol must be in (0, 1)");
  if (!(atol > 0.0) || !std::isfinite(atol)) return fail("atol must be > 0");
  if (!(initial_dt > 0.0) || !std::isfinite(initial_dt)) return fail("initial_dt must be > 0");
  if (!(min_dt > 0.0) || min_dt > initial_dt) return fail("min_dt must be in (0, initial_dt]");
  if (!(max_dt >= 0.0) || !std::isfinite(max_dt)) return fail("max_dt must be >= 0");
  if (max_steps < 1) return fail("max_steps must be >= 1");
  return true;
}

}  // namespace railopt::ode
