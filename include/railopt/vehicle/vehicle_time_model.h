// The `vehicle-time` model (railopt::Model): the 15-DOF car of the `vehicle`
// model, with the same parameter keys, integrated in time on synthesized track
// (time_domain_car.h), with ideal, lag or nonlinear pneumatic actuators, bump
// stops and failures, over an ensemble of track realizations. Metric names and
// conventions: docs/vehicle-time.md.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "../../../src/vehicle/time_domain_car.h"
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {

// Every input of one evaluation, internal units.
struct VehicleTimeDesign {
  VehicleDesign car;  // its actuator ideal, lag1 or lag2 unless `pneumatic` is set
  std::optional<PneumaticTrucks> pneumatic;
  TimeDomainOptions sim;
  std::uint64_t seed = 1;  // realization i uses the track of seed + i
  int realizations = 4;    // >= 2 (the standard errors)
};

// Reads a ParameterSet of the vehicle-time schema (converting to internal units).
VehicleTimeDesign TimeDesignFromParameters(const ParameterSet& parameters);

class VehicleTimeModel final : public VehicleSchemaModel<VehicleTimeModel> {
 public:
  // The schema: VehicleSchema() with track.seed, track.realizations, sim.*,
  // bumpstop.* and failure.truck.
  VehicleTimeModel();
  std::string_view name() const override { return "vehicle-time"; }
  std::string_view description() const override;
  std::vector<std::string> metric_names() const override;
  // The valve and air figures with a pneumatic actuator (valve saturation with
  // its spool valve), the standard errors from two realizations
  // (vehicle/metric_requirements.cc).
  bool ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                      MetricRequirement* needed) const override;
  void Validate(const ParameterSet& parameters) const override;
  Evaluation Evaluate(const ParameterSet& parameters,
                      const EvaluationOptions& options) const override;

  // The same evaluation on a design struct: the realizations run in parallel
  // (OpenMP) unless the caller is already inside a parallel region.
  static Evaluation EvaluateDesign(const VehicleTimeDesign& design,
                                   const EvaluationOptions& options);
};

}  // namespace railopt::vehicle
