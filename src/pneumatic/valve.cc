#include <railopt/pneumatic/valve.h>

#include <algorithm>
#include <cmath>

#include <railopt/core/error.h>

namespace railopt::pneumatic {

bool SupplyConditions::IsValid(std::string* error) const {
  if (!(exhaust_pressure > 0.0)) {
    if (error) *error = "exhaust pressure must be > 0 psia";
    return false;
  }
  if (!(supply_pressure > exhaust_pressure)) {
    if (error) *error = "supply pressure must exceed the exhaust pressure";
    return false;
  }
  if (!(temperature > 0.0)) {
    if (error) *error = "supply temperature must be > 0 degR";
    return false;
  }
  return true;
}

bool ValveOptions::IsValid(std::string* error) const {
  if (!(max_area > 0.0) || !std::isfinite(max_area)) {
    if (error) *error = "valve max area must be > 0";
    return false;
  }
  if (!(switch_time >= 0.0) || !(dead_zone >= 0.0)) {
    if (error) *error = "valve switch time and dead zone must be >= 0";
    return false;
  }
  if (!(bandwidth_hz >= 0.0) || !std::isfinite(bandwidth_hz)) {
    if (error) *error = "valve bandwidth must be finite and >= 0 Hz (0 = instantaneous)";
    return false;
  }
  if (!(iso_critical_ratio >= 0.0 && iso_critical_ratio < 1.0)) {
    if (error) *error = "ISO 6358 critical ratio b must be in [0, 1)";
    return false;
  }
  return true;
}

ServoValve::ServoValve(const ValveOptions& options, const SupplyConditions& supply,
                       const GasProperties& gas, Failure failure)
    : options_(options),
      supply_(supply),
      orifice_(gas),
      failure_(failure),
      inv_sqrt_t_(1.0 / std::sqrt(supply.temperature)) {
  std::string error;
  RAILOPT_CHECK(options.IsValid(&error), error);
  RAILOPT_CHECK(supply.IsValid(&error), error);
  // Reference state of the ISO valve: exhaust (free) air at the supply temperature.
  iso_per_area_.reference_temperature = supply.temperature;
  iso_per_area_.reference_density = supply.exhaust_pressure / (gas.R * supply.temperature);
  iso_per_area_.critical_ratio = options.iso_critical_ratio;
  iso_per_area_.sonic_conductance = SonicConductanceForArea(
      orifice_, 1.0, iso_per_area_.reference_density, iso_per_area_.reference_temperature);
}

}  // namespace railopt::pneumatic
