// The vehicle model's output spectra as a SpectralModel (model/spectral.h):
// DesignFromParameters, then ComputeVehicleSpectra. VehicleModel::spectral()
// returns one; identify studies fit these PSDs.
//
// Outputs (unit of the output; PSD in unit^2/Hz): front_accel_g, rear_accel_g,
// cg_accel_g (g), yaw_accel_rad_s2, roll_accel_rad_s2 (rad/s^2),
// front_stroke_in, rear_stroke_in (in), front/rear_actuator_force_lb (lb, per
// actuator), front/rear_actuator_velocity_ft_s (ft/s).
//
// Thread safety: stateless; every method may be called concurrently.
#pragma once

#include <string>
#include <vector>

#include <railopt/model/spectral.h>

namespace railopt::vehicle {

class VehicleSpectraAdapter final : public SpectralModel {
 public:
  std::vector<SpectralOutput> Outputs() const override;
  // UserError "the vehicle model has no output PSD '...' (known: ...)".
  void CheckOutputs(const std::vector<std::string>& outputs) const override;
  // Parameters the design cannot be built from are kInfeasibleDesign; otherwise
  // the status of ComputeVehicleSpectra (kUnstable for an unstable closed loop),
  // with *reason. The critical speed is not computed.
  EvaluationStatus Compute(const ParameterSet& parameters, const std::vector<double>& f_hz,
                           const std::vector<std::string>& outputs,
                           std::vector<std::vector<double>>* psd,
                           std::string* reason) const override;
};

}  // namespace railopt::vehicle
