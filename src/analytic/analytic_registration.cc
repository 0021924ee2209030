// The analytic models in the model registry (include/railopt/model/model_registry.h).
#include <railopt/analytic/oscillator_model.h>
#include <railopt/model/model_registry.h>

namespace railopt::analytic {

RAILOPT_REGISTER_MODEL("oscillator", [] { return std::make_unique<OscillatorModel>(); });

}  // namespace railopt::analytic
