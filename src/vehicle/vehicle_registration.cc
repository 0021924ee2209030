// The vehicle models in the model registry (include/railopt/model/model_registry.h).
#include <railopt/model/model_registry.h>
#include <railopt/vehicle/modes_model.h>
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>

namespace railopt::vehicle {

RAILOPT_REGISTER_MODEL("vehicle", [] { return std::make_unique<VehicleModel>(); });
RAILOPT_REGISTER_MODEL("modes", [] { return std::make_unique<ModesModel>(); });
RAILOPT_REGISTER_MODEL("vehicle-time", [] { return std::make_unique<VehicleTimeModel>(); });

}  // namespace railopt::vehicle
