#include <railopt/runner/model_registry.h>

#include <map>

#include <railopt/analytic/oscillator_model.h>
#if HAVE_RAILOPT_PNEUMATIC
#include <railopt/pneumatic/pneumatic_models.h>
#endif
#if HAVE_RAILOPT_VEHICLE
#include <railopt/vehicle/vehicle_model.h>
#include <railopt/vehicle/vehicle_time_model.h>
#endif

namespace railopt::runner {
namespace {

std::map<std::string, ModelFactory>& Registry() {
  static std::map<std::string, ModelFactory>* registry = [] {
    auto* models = new std::map<std::string, ModelFactory>();
    // Models of the core libraries linked into this build are listed here.
    (*models)["oscillator"] = [] { return std::make_unique<analytic::OscillatorModel>(); };
#if HAVE_RAILOPT_PNEUMATIC
    for (const auto& name : pneumatic::PneumaticModelNames()) {
      (*models)[name] = [name] { return pneumatic::MakePneumaticModel(name); };
    }
#endif
#if HAVE_RAILOPT_VEHICLE
    (*models)["vehicle"] = [] { return std::make_unique<vehicle::VehicleModel>(); };
    (*models)["modes"] = [] { return std::make_unique<vehicle::ModesModel>(); };
    (*models)["vehicle-time"] = [] { return std::make_unique<vehicle::VehicleTimeModel>(); };
#endif
    return models;
  }();
  return *registry;
}

}  // namespace

std::unique_ptr<Model> MakeModel(const std::string& name) {
  const auto it = Registry().find(name);
  if (it == Registry().end()) return nullptr;
  return it->second();
}

std::vector<std::string> ModelNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Registry()) names.push_back(name);
  return names;
}

void RegisterModel(const std::string& name, ModelFactory factory) {
  Registry()[name] = std::move(factory);
}

}  // namespace railopt::runner
