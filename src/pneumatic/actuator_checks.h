// The checks every actuator options struct shares (internal to src/pneumatic):
// the linearized actuator's and the nonlinear truck actuator's.
#pragma once

#include <cmath>
#include <string>

namespace railopt::pneumatic::internal {

// polytropic n in [1, 1.4], k_f finite and >= 0, and the geometry, gas, supply
// and valve valid. Options: any struct with those fields.
template <class Options>
bool ValidActuatorParts(const Options& o, std::string* error) {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(o.polytropic_n >= 1.0 && o.polytropic_n <= 1.4))
    return fail("polytropic n must be in [1, 1.4]");
  if (!(o.kf >= 0.0) || !std::isfinite(o.kf)) return fail("kf must be finite and >= 0");
  std::string sub;
  if (!o.geometry.IsValid(&sub) || !o.gas.IsValid(&sub) || !o.supply.IsValid(&sub) ||
      !o.valve.IsValid(&sub))
    return fail(sub);
  return true;
}

}  // namespace railopt::pneumatic::internal
