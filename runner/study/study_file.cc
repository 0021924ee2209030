#include <railopt/runner/study/study_file.h>

#include <toml++/toml.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <railopt/core/units.h>
#include <railopt/model/model_registry.h>
#include <railopt/runner/study/study_kind.h>
#include <railopt/runner/study/study_search.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;

void Flatten(const std::string& file, const toml::table& table, const std::string& prefix,
             std::vector<Assignment>* out) {
  for (auto&& [name, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (prefix.empty() && (name.str() == "study" || name.str() == "data")) continue;
    if (const auto* sub = node.as_table()) {
      Flatten(file, *sub, key, out);
    } else {
      out->push_back(Assignment{key, LeafValue(file, key, node), Where(file, node)});
    }
  }
}

void LoadParameters(const std::string& path, int depth, std::vector<Assignment>* out) {
  if (depth > 8)
    throw UserError(SourceLocation{path, 0}, "study.include", "includes nest too deep");
  const toml::table root = ParseTomlFile(path);
  if (const auto* study = root["study"].as_table()) {
    if (const toml::node* include = study->get("include")) {
      const auto* list = include->as_array();
      if (list == nullptr)
        throw UserError(Where(path, *include), "study.include", "expected an array of paths");
      for (const auto& entry : *list) {
        const auto* text = entry.as_string();
        if (text == nullptr)
          throw UserError(Where(path, entry), "study.include", "expected a path string");
        LoadParameters(RelativeTo(path, text->get()), depth + 1, out);
      }
    }
  }
  Flatten(path, root, "", out);
}

}  // namespace

std::string RelativeTo(const std::string& file, const std::string& relative) {
  const fs::path target(relative);
  if (target.is_absolute()) return target.string();
  return (fs::path(file).parent_path() / target).lexically_normal().string();
}

namespace {

// A design (or other) study where a model study is expected: say so, and name
// the model study it varies, before its keys read as unknown ones.
void RejectOtherKinds(const std::string& path, const toml::table& study, std::string_view taker) {
  const toml::node* kind = study.get("kind");
  const auto* name = kind != nullptr ? kind->as_string() : nullptr;
  if (name == nullptr || name->get() == DefaultStudyKind().name()) return;
  std::string model;
  if (const auto* text = study["model"].as_string()) model = ", " + text->get();
  throw UserError(Where(path, *kind), "study.kind",
                  path + " is a " + name->get() + " study; " + std::string(taker) +
                      " takes a model study such as its model" + model);
}

}  // namespace

ModelStudy LoadModelStudy(const std::string& name_or_path, std::string_view taker) {
  const std::string found = FindStudyFile(name_or_path);
  const std::string& path = found.empty() ? name_or_path : found;
  const toml::table root = ParseTomlFile(path);
  const auto* study = root["study"].as_table();
  if (study == nullptr) throw UserError(SourceLocation{path, 1}, "study", "missing [study] table");
  RejectOtherKinds(path, *study, taker);
  CheckKeys(path, *study, "study.", {"kind", "model", "name", "description", "include"});
  ModelStudy result;
  result.path = path;
  result.model_name = GetString(path, *study, "model", "study.", true);
  result.name = GetString(path, *study, "name", "study.", false, fs::path(path).stem().string());
  result.description = GetString(path, *study, "description", "study.", false);
  if (const toml::node* kind = study->get("kind")) {
    const auto* text = kind->as_string();
    CheckModelStudyKind(Where(path, *kind), text != nullptr ? text->get() : std::string());
  }
  LoadParameters(path, 0, &result.assignments);
  return result;
}

Assignment ParseOverride(const std::string& text) {
  const SourceLocation where{"<command line --set " + text + ">", 0};
  const size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw UserError(where, "", "expected KEY=VALUE");
  }
  Assignment assignment;
  assignment.key = text.substr(0, equals);
  assignment.where = where;
  const std::string value = text.substr(equals + 1);
  try {
    const toml::table parsed = toml::parse("v = " + value);
    assignment.value = LeafValue(where.file, assignment.key, *parsed.get("v"));
  } catch (const toml::parse_error&) {
    assignment.value = value;  // a bare word: a choice or "NUMBER UNIT"
  }
  return assignment;
}

void Apply(const Assignment& assignment, ParameterSet* parameters) {
  const ParameterSpec* spec = parameters->schema().Find(assignment.key);
  if (spec == nullptr) {
    throw UserError(assignment.where, assignment.key, "unknown key (see `railopt keys`)");
  }
  const auto* text = std::get_if<std::string>(&assignment.value);
  if (spec->kind == ParameterSpec::Kind::kPath && text != nullptr && !text->empty()) {
    // Relative to the study file that wrote it; from the command line, to the
    // working directory. The file must exist.
    const bool from_file = assignment.where.line > 0 || fs::exists(assignment.where.file);
    const std::string resolved = from_file ? RelativeTo(assignment.where.file, *text)
                                           : fs::absolute(*text).lexically_normal().string();
    if (!fs::exists(resolved)) {
      throw UserError(assignment.where, assignment.key, "file not found: " + resolved);
    }
    parameters->Set(assignment.key, resolved, assignment.where);
    return;
  }
  if (spec->kind != ParameterSpec::Kind::kReal || text == nullptr) {
    parameters->Set(assignment.key, assignment.value, assignment.where);
    return;
  }
  // "NUMBER UNIT": convert to the key's own unit.
  char* end = nullptr;
  const double number = std::strtod(text->c_str(), &end);
  if (end == text->c_str()) {
    throw UserError(assignment.where, assignment.key,
                    "expected a number or \"NUMBER UNIT\", got \"" + *text + "\"");
  }
  std::string unit(end);
  while (!unit.empty() && unit.front() == ' ') unit.erase(unit.begin());
  std::string error;
  const auto converted = units::Convert(number, unit, spec->unit, &error);
  if (!converted) {
    throw UserError(assignment.where, assignment.key,
                    error + " (the key's unit is '" + spec->unit + "')");
  }
  parameters->Set(assignment.key, *converted, assignment.where);
}

ResolvedModel Resolve(const ModelStudy& study, const std::vector<Assignment>& overrides) {
  std::unique_ptr<Model> model = MakeModel(study.model_name);
  if (model == nullptr) {
    std::string names;
    for (const auto& name : ModelNames()) names += (names.empty() ? "" : ", ") + name;
    throw UserError(SourceLocation{study.path, 0}, "study.model",
                    "unknown model '" + study.model_name + "' (known: " + names + ")");
  }
  ParameterSet parameters(&model->schema());
  for (const auto& assignment : study.assignments) Apply(assignment, &parameters);
  for (const auto& assignment : overrides) Apply(assignment, &parameters);
  model->Validate(parameters);
  return ResolvedModel{std::move(model), std::move(parameters)};
}

}  // namespace railopt::runner
