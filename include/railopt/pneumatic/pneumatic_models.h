// The pneumatic models (railopt::Model) and their registry names:
//   "airmass"             single-mass vehicle, AIRMASS.FOR (section 4.5c)
//   "valve-step"          valve-actuator step response, VALVE.FOR (section 4.5b)
//   "stroke-disturbance"  valve-actuator under a sinusoidal stroke, STROKE.FOR
//   "pneumatic-sizing"    sizing and thermodynamics figures (3.5, 4.4-4.5, 5.5)
// Each registers itself under that name (pneumatic_registration.cc, the
// railopt::pneumatic_models target; include/railopt/model/model_registry.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <railopt/model/model.h>

namespace railopt::pneumatic {

std::unique_ptr<Model> MakeAirmassModel();
std::unique_ptr<Model> MakeValveStepModel();
std::unique_ptr<Model> MakeStrokeDisturbanceModel();
std::unique_ptr<Model> MakeSizingModel();

}  // namespace railopt::pneumatic
