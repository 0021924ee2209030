// The models railopt knows, by the name a study file gives in `model = "..."`.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <railopt/model/model.h>

namespace railopt::runner {

using ModelFactory = std::function<std::unique_ptr<Model>()>;

// nullptr for an unknown name.
std::unique_ptr<Model> MakeModel(const std::string& name);
std::vector<std::string> ModelNames();

// Adds a model (tests register small analytic models this way). Not thread-safe:
// call before any study runs.
void RegisterModel(const std::string& name, ModelFactory factory);

}  // namespace railopt::runner
