// The Table 2.4.1 car (baseline, as tested) for the vehicle tests: the
// differences from the Table 3.4.1 defaults of VehicleParameters, in internal
// units (lbf, in, s). studies/data/table-2.4.1.toml holds the same set for the
// studies.
#pragma once

#include <railopt/vehicle/lateral_model.h>

namespace railopt::vehicle {

inline VehicleParameters Table241() {
  VehicleParameters q;
  q.a11 = 0.025;
  q.delta0 = 0.025;
  q.f11 = 1.0e6;
  q.f12 = 8500 * 12.0;
  q.f22 = 80 * 144.0;
  q.f33 = 1.0e6;  // printed 8.0e6: an OCR slip (docs/vehicle.md)
  q.conicity = 0.025;
  q.kpy = 480000 / 12.0;
  q.kpx = 960000 / 12.0;
  q.cpy = 2020 / 12.0;
  q.cpx = 2850 / 12.0;
  q.ksy = 24000 / 12.0;
  q.kz = 22200 / 12.0;
  q.csz = 2000 / 12.0;
  q.passenger_z = -1.7 * 12.0;
  return q;
}

}  // namespace railopt::vehicle
