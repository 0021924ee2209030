#include <railopt/runner/study/toml_util.h>

#include <cmath>
#include <filesystem>

namespace railopt::runner {

SourceLocation Where(const std::string& file, const toml::node& node) {
  // A value --set put into a study's table names the command line.
  const auto& from = node.source().path;
  if (from != nullptr && !from->empty() && from->front() == '<') return SourceLocation{*from, 0};
  return SourceLocation{file, static_cast<int>(node.source().begin.line)};
}

toml::table ParseTomlFile(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw UserError(SourceLocation{path, 0}, "", "file not found");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& error) {
    throw UserError(SourceLocation{path, static_cast<int>(error.source().begin.line)}, "",
                    "TOML syntax error: " + std::string(error.description()));
  }
}

toml::table ParseTomlText(const std::string& text, const std::string& path) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& error) {
    throw UserError(SourceLocation{path, static_cast<int>(error.source().begin.line)}, "",
                    "TOML syntax error: " + std::string(error.description()));
  }
}

void CheckKeys(const std::string& file, const toml::table& table, const std::string& context,
               const std::set<std::string>& allowed) {
  for (auto&& [name, node] : table) {
    if (allowed.count(std::string(name.str())) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw UserError(Where(file, node), context + std::string(name.str()),
                      "unknown key (allowed: " + list + ")");
    }
  }
}

namespace {
const toml::node* Required(const std::string& file, const toml::table& table,
                           const std::string& key, const std::string& context, bool required) {
  const toml::node* node = table.get(key);
  if (node == nullptr && required) {
    throw UserError(SourceLocation{file, static_cast<int>(table.source().begin.line)},
                    context + key, "missing required key");
  }
  return node;
}
}  // namespace

std::string GetString(const std::string& file, const toml::table& table, const std::string& key,
                      const std::string& context, bool required, const std::string& fallback) {
  const toml::node* node = Required(file, table, key, context, required);
  if (node == nullptr) return fallback;
  const auto* text = node->as_string();
  if (text == nullptr) throw UserError(Where(file, *node), context + key, "expected a string");
  return text->get();
}

double GetNumber(const std::string& file, const toml::table& table, const std::string& key,
                 const std::string& context, bool required, double fallback) {
  const toml::node* node = Required(file, table, key, context, required);
  if (node == nullptr) return fallback;
  const auto value = node->value<double>();
  if (!value || !std::isfinite(*value) || node->is_boolean()) {
    throw UserError(Where(file, *node), context + key, "expected a finite number");
  }
  return *value;
}

std::string QuotedAlternatives(const std::vector<std::string>& names) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    text += i == 0 ? "" : (i + 1 == names.size() ? " or " : ", ");
    text += "\"" + names[i] + "\"";
  }
  return text;
}

std::int64_t GetInteger(const std::string& file, const toml::table& table, const std::string& key,
                        const std::string& context, bool required, std::int64_t fallback) {
  const toml::node* node = Required(file, table, key, context, required);
  if (node == nullptr) return fallback;
  const auto* integer = node->as_integer();
  if (integer == nullptr) throw UserError(Where(file, *node), context + key, "expected an integer");
  return integer->get();
}

ParameterValue LeafValue(const std::string& file, const std::string& key, const toml::node& node) {
  if (const auto* real = node.as_floating_point()) {
    const double value = real->get();
    if (!std::isfinite(value)) {
      throw UserError(Where(file, node), key, "value must be finite, got " + std::to_string(value));
    }
    return value;
  }
  if (const auto* integer = node.as_integer()) return static_cast<std::int64_t>(integer->get());
  if (const auto* flag = node.as_boolean()) return flag->get();
  if (const auto* text = node.as_string()) return text->get();
  throw UserError(Where(file, node), key,
                  "unsupported value type (expected a number, boolean or string)");
}

std::vector<ContextTable> ArrayOfTables(const std::string& file, const toml::table& root,
                                        const std::string& name) {
  std::vector<ContextTable> tables;
  const toml::node* node = root.get(name);
  if (node == nullptr) return tables;
  const auto* list = node->as_array();
  if (list == nullptr) throw UserError(Where(file, *node), name, "expected [[" + name + "]]");
  for (size_t i = 0; i < list->size(); ++i) {
    ContextTable entry{(*list)[i].as_table(), name + "[" + std::to_string(i) + "]."};
    if (entry.table == nullptr)
      throw UserError(Where(file, (*list)[i]), entry.context, "expected a table");
    tables.push_back(std::move(entry));
  }
  return tables;
}

std::vector<Assignment> InlineAssignments(const std::string& file, const toml::node& node,
                                          const std::string& context) {
  const auto* table = node.as_table();
  if (table == nullptr) throw UserError(Where(file, node), context, "expected a table");
  std::vector<Assignment> assignments;
  for (auto&& [key, value] : *table) {
    const std::string name(key.str());
    assignments.push_back(Assignment{name, LeafValue(file, name, value), Where(file, value)});
  }
  return assignments;
}

}  // namespace railopt::runner
