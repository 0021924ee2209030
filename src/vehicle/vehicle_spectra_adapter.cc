#include <railopt/vehicle/vehicle_spectra_adapter.h>

#include <utility>

#include <railopt/core/error.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

using SpectrumMember = std::vector<double> VehicleSpectra::*;
struct OutputEntry {
  const char* name;
  const char* unit;
  SpectrumMember member;
};
const OutputEntry kOutputs[] = {
    {"front_accel_g", "g", &VehicleSpectra::front_accel_g},
    {"rear_accel_g", "g", &VehicleSpectra::rear_accel_g},
    {"cg_accel_g", "g", &VehicleSpectra::cg_accel_g},
    {"yaw_accel_rad_s2", "rad/s^2", &VehicleSpectra::yaw_accel_rad_s2},
    {"roll_accel_rad_s2", "rad/s^2", &VehicleSpectra::roll_accel_rad_s2},
    {"front_stroke_in", "in", &VehicleSpectra::front_stroke_in},
    {"rear_stroke_in", "in", &VehicleSpectra::rear_stroke_in},
    {"front_actuator_force_lb", "lb", &VehicleSpectra::front_actuator_force_lb},
    {"rear_actuator_force_lb", "lb", &VehicleSpectra::rear_actuator_force_lb},
    {"front_actuator_velocity_ft_s", "ft/s", &VehicleSpectra::front_actuator_velocity_ft_s},
    {"rear_actuator_velocity_ft_s", "ft/s", &VehicleSpectra::rear_actuator_velocity_ft_s},
};

const OutputEntry* FindOutput(const std::string& name) {
  for (const auto& entry : kOutputs) {
    if (name == entry.name) return &entry;
  }
  return nullptr;
}

}  // namespace

std::vector<SpectralOutput> VehicleSpectraAdapter::Outputs() const {
  std::vector<SpectralOutput> outputs;
  for (const auto& entry : kOutputs) outputs.push_back({entry.name, entry.unit});
  return outputs;
}

void VehicleSpectraAdapter::CheckOutputs(const std::vector<std::string>& outputs) const {
  for (const auto& name : outputs) {
    if (FindOutput(name) == nullptr) {
      std::string known;
      for (const auto& entry : kOutputs)
        known += std::string(known.empty() ? "" : ", ") + entry.name;
      throw UserError("the vehicle model has no output PSD '" + name + "' (known: " + known + ")");
    }
  }
}

EvaluationStatus VehicleSpectraAdapter::Compute(const ParameterSet& parameters,
                                                const std::vector<double>& f_hz,
                                                const std::vector<std::string>& outputs,
                                                std::vector<std::vector<double>>* psd,
                                                std::string* reason) const {
  VehicleDesign design;
  try {
    design = DesignFromParameters(parameters);
  } catch (const UserError& e) {
    *reason = e.what();
    return EvaluationStatus::kInfeasibleDesign;
  }
  design.compute_critical_speed = false;  // not needed for spectra: keeps evaluations cheap
  VehicleSpectra spectra = ComputeVehicleSpectra(design, f_hz);
  if (spectra.status != EvaluationStatus::kOk) {
    *reason = spectra.reason;
    return spectra.status;
  }
  psd->resize(outputs.size());
  for (size_t i = 0; i < outputs.size(); ++i) {
    const OutputEntry* entry = FindOutput(outputs[i]);
    RAILOPT_CHECK(entry != nullptr, "output checked before the fit");
    (*psd)[i] = std::move(spectra.*(entry->member));
  }
  return EvaluationStatus::kOk;
}

}  // namespace railopt::vehicle
