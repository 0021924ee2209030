// The pneumatic models (railopt::Model) and their registry names:
//   "airmass"             single-mass vehicle, AIRMASS.FOR (section 4.5c)
//   "valve-step"          valve-actuator step response, VALVE.FOR (section 4.5b)
//   "stroke-disturbance"  valve-actuator under a sinusoidal stroke, STROKE.FOR
//   "pneumatic-sizing"    sizing and thermodynamics figures (3.5, 4.4-4.5, 5.5)
// The runner's registry (runner/model_registry.cc) lists them with
// PneumaticModelNames() and MakePneumaticModel().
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

std::vector<std::string> PneumaticModelNames();
// nullptr for a name that is not a pneumatic model.
std::unique_ptr<Model> MakePneumaticModel(const std::string& name);

}  // namespace railopt::pneumatic
