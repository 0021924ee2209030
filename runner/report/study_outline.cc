// The outline of the recorded study text that the report needs: a lenient
// reading of the TOML (a study that no longer parses, or parses with keys this
// version does not know, still gets its report).
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "runner/report/study_folder.h"
#include "runner/toml_util.h"

namespace railopt::runner::report {
namespace {

std::vector<std::string> StringArray(const toml::node* node) {
  std::vector<std::string> out;
  if (const auto* array = node ? node->as_array() : nullptr) {
    for (const auto& item : *array) {
      if (auto s = item.value<std::string>()) out.push_back(*s);
    }
  }
  return out;
}

void ReadVariables(const toml::table& root, StudyFolder* f) {
  if (const auto* variables = root["variables"].as_array()) {
    for (const auto& node : *variables) {
      const auto* t = node.as_table();
      if (t == nullptr) continue;
      VariableInfo v;
      v.key = (*t)["key"].value_or(std::string());
      v.log = (*t)["scale"].value_or(std::string("linear")) == "log";
      if (!v.key.empty()) f->variables.push_back(v);
    }
  }
}

void ReadConstraints(const toml::table& root, StudyFolder* f) {
  if (const auto* constraints = root["constraints"].as_array()) {
    for (const auto& node : *constraints) {
      const auto* t = node.as_table();
      if (t == nullptr) continue;
      ConstraintInfo c;
      c.metric = (*t)["metric"].value_or(std::string());
      c.is_max = t->contains("max");
      c.bound = (*t)[c.is_max ? "max" : "min"].value_or(0.0);
      if (!c.metric.empty()) f->constraints.push_back(c);
    }
  }
  if (const auto* optimizer = root["optimizer"].as_table()) {
    f->constraint_tolerance =
        (*optimizer)["constraint_tolerance"].value_or(f->constraint_tolerance);
  }
}

void ReadObjectives(const toml::table& root, StudyFolder* f) {
  f->objective_metrics = StringArray(root["objectives"]["metrics"].node());
  if (const auto* terms = root["objective"]["terms"].as_array()) {
    for (const auto& t : *terms) {
      if (const auto* table = t.as_table()) {
        const std::string metric = (*table)["metric"].value_or(std::string());
        if (!metric.empty()) f->objective_terms.push_back(metric);
      }
    }
  }
}

// The title, and the model study the designs vary with its `set`.
void ReadStudyTable(const toml::table& root, StudyFolder* f) {
  const auto* study = root["study"].as_table();
  if (study == nullptr) return;
  if (f->title.empty()) f->title = (*study)["description"].value_or(std::string());
  const std::string model = (*study)["model"].value_or(std::string());
  if (model.empty() || !f->kind_report->reads_model_study()) return;
  f->model_path = RelativeTo(f->study_path, model);
  try {
    if (const toml::node* set = study->get("set")) {
      f->base_assignments = InlineAssignments(f->study_path, *set, "study.set");
    }
  } catch (const UserError& error) {
    f->warnings.push_back(std::string("study.set: ") + error.what());
  }
}

}  // namespace

void ReadStudyFile(StudyFolder* f) {
  if (f->study_text.empty()) return;
  toml::table root;
  try {
    root = toml::parse(f->study_text, f->study_path);
  } catch (const toml::parse_error& error) {
    f->warnings.push_back("the study file does not parse: " + std::string(error.description()));
    return;
  }
  ReadVariables(root, f);
  ReadConstraints(root, f);
  ReadObjectives(root, f);
  ReadStudyTable(root, f);
}

}  // namespace railopt::runner::report
