// The models railopt knows, by the name a study file gives in `model = "..."`.
// Each model registers itself once, in its own library, with a registration
// line in that library's `*_registration.cc`:
//   RAILOPT_REGISTER_MODEL("vehicle", [] { return std::make_unique<VehicleModel>(); });
// The registration files form the library's `railopt::<library>_models` target,
// linked whole (a static library's unreferenced objects would otherwise be
// dropped, and their registrations with them; cmake/RailoptOptions.cmake).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <railopt/model/model.h>

namespace railopt {

using ModelFactory = std::function<std::unique_ptr<Model>()>;

// nullptr for an unknown name.
std::unique_ptr<Model> MakeModel(const std::string& name);
std::vector<std::string> ModelNames();

// Adds a model, or replaces the one of that name (tests register small
// analytic models this way). Not thread-safe: call before any study runs.
// Returns true, so that a registration line can initialize a static.
bool RegisterModel(const std::string& name, ModelFactory factory);

}  // namespace railopt

#define RAILOPT_MODEL_REGISTRATION_NAME_(line) railopt_model_registered_##line
#define RAILOPT_MODEL_REGISTRATION_NAME(line) RAILOPT_MODEL_REGISTRATION_NAME_(line)
// One model's registration, at static initialization (namespace scope).
#define RAILOPT_REGISTER_MODEL(name, factory)                                       \
  [[maybe_unused]] static const bool RAILOPT_MODEL_REGISTRATION_NAME(__COUNTER__) = \
      ::railopt::RegisterModel(name, factory)
