// The pneumatic models in the model registry (include/railopt/model/model_registry.h).
#include <railopt/model/model_registry.h>
#include <railopt/pneumatic/pneumatic_models.h>

namespace railopt::pneumatic {

RAILOPT_REGISTER_MODEL("airmass", MakeAirmassModel);
RAILOPT_REGISTER_MODEL("valve-step", MakeValveStepModel);
RAILOPT_REGISTER_MODEL("stroke-disturbance", MakeStrokeDisturbanceModel);
RAILOPT_REGISTER_MODEL("pneumatic-sizing", MakeSizingModel);

}  // namespace railopt::pneumatic
