// The "modes" model: the car's eigenvalues as natural frequencies, damping
// ratios and dominant degrees of freedom (Figure 2.4.2), and its critical speed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {

class ModesModel final : public VehicleSchemaModel<ModesModel> {
 public:
  static constexpr int kMaxModes = 16;  // metrics mode_1 .. mode_16 (absent past num_modes)
  // The schema: VehicleSchema() and modes.f_max_hz.
  ModesModel();
  std::string_view name() const override { return "modes"; }
  std::string_view description() const override;
  std::vector<std::string> metric_names() const override;
  // The critical speed with solver.compute_critical_speed (the modes past
  // num_modes are absent too, but that depends on the car, not the keys).
  bool ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                      MetricRequirement* needed) const override;
  Evaluation Evaluate(const ParameterSet& parameters,
                      const EvaluationOptions& options) const override;
};

}  // namespace railopt::vehicle
