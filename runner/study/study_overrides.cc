#include <railopt/runner/study/study_overrides.h>

#include <sstream>
#include <string>
#include <variant>

#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

std::string FirstPart(const std::string& key) { return key.substr(0, key.find('.')); }

// The override's value as a TOML node whose source is the command line.
toml::table ValueNode(const Assignment& assignment) {
  std::ostringstream text;
  std::visit([&](const auto& value) { text << toml::value(value); }, assignment.value);
  return ParseTomlText("v = " + text.str(), assignment.where.file);
}

void SetInTable(const std::string& path, const Assignment& assignment, toml::table* root) {
  toml::table* table = root;
  std::string key = assignment.key;
  for (size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.')) {
    const std::string part = key.substr(0, dot);
    key = key.substr(dot + 1);
    toml::node* child = table->get(part);
    if (child == nullptr) child = table->insert(part, toml::table{}).first->second.as_table();
    table = child->as_table();
    if (table == nullptr) {
      throw UserError(assignment.where, assignment.key,
                      "'" + part + "' is not a table in " + path + " (an array of tables is " +
                          "edited in the file)");
    }
  }
  toml::table value = ValueNode(assignment);
  table->insert_or_assign(key, std::move(*value.get("v")));
}

}  // namespace

RunOptions WithStudyOverrides(const StudySource& source, const RunOptions& options) {
  RunOptions out = options;
  if (options.overrides.empty() || StudyKindOf(source).is_single_evaluation()) return out;
  const toml::table root = ParseTomlText(source.text, source.path);
  out.overrides.clear();
  for (const Assignment& assignment : options.overrides) {
    const std::string first = FirstPart(assignment.key);
    const toml::node* section = root.get(first);
    const bool study_key = first != "study" && section != nullptr && section->is_table() &&
                           assignment.key.find('.') != std::string::npos;
    (study_key ? out.study_overrides : out.overrides).push_back(assignment);
  }
  return out;
}

toml::table ParseStudyRoot(const StudySource& source, const RunOptions& options) {
  toml::table root = ParseTomlText(source.text, source.path);
  for (const Assignment& assignment : options.study_overrides)
    SetInTable(source.path, assignment, &root);
  return root;
}

}  // namespace railopt::runner
