#include <railopt/model/model_registry.h>

#include <map>

namespace railopt {
namespace {

// Filled at static initialization by the models' registration lines.
std::map<std::string, ModelFactory>& Registry() {
  static std::map<std::string, ModelFactory> registry;
  return registry;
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

bool RegisterModel(const std::string& name, ModelFactory factory) {
  Registry()[name] = std::move(factory);
  return true;
}

}  // namespace railopt
