#include <railopt/pneumatic/chamber.h>

#include <cmath>

#include <railopt/core/error.h>

namespace railopt::pneumatic {

bool ActuatorGeometry::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(dead_volume >= 0.0)) return fail("dead volume must be >= 0");
  if (kind == ActuatorKind::kAirspring) {
    if (!(nominal_volume + dead_volume > 0.0)) return fail("chamber volume must be > 0");
    if (!std::isfinite(volume_gain) || !std::isfinite(nominal_area) || !std::isfinite(area_gain))
      return fail("airspring coefficients must be finite");
  } else {
    if (!(cylinder_area > 0.0)) return fail("cylinder area must be > 0");
    if (!(cylinder_half_stroke > 0.0)) return fail("cylinder half stroke must be > 0");
    if (!(dead_volume > 0.0)) return fail("a cylinder needs a dead volume > 0");
  }
  return true;
}

double ActuatorGeometry::v0() const {
  return kind == ActuatorKind::kAirspring ? nominal_volume + dead_volume
                                          : dead_volume + cylinder_area * cylinder_half_stroke;
}
double ActuatorGeometry::avo() const {
  return kind == ActuatorKind::kAirspring ? volume_gain : cylinder_area;
}
double ActuatorGeometry::apo() const {
  return kind == ActuatorKind::kAirspring ? nominal_area : cylinder_area;
}
double ActuatorGeometry::cap() const { return kind == ActuatorKind::kAirspring ? area_gain : 0.0; }

Actuator::Actuator(const ActuatorGeometry& geometry)
    : v0_(geometry.v0()), avo_(geometry.avo()), apo_(geometry.apo()), cap_(geometry.cap()) {
  std::string error;
  RAILOPT_CHECK(geometry.IsValid(&error), error);
}

}  // namespace railopt::pneumatic
