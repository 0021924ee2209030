// Reading study-file tables with errors that name the file, line and key.
// Internal to runner/.
#pragma once

#include <toml++/toml.h>
#include <initializer_list>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <railopt/core/enum_names.h>
#include <railopt/core/error.h>
#include <railopt/runner/study/study_file.h>

namespace railopt::runner {

SourceLocation Where(const std::string& file, const toml::node& node);
toml::table ParseTomlFile(const std::string& path);
// The text of a file read earlier (errors name `path` and the line).
toml::table ParseTomlText(const std::string& text, const std::string& path);
// Rejects any key of `table` not in `allowed`; `context` prefixes the key ("study.").
void CheckKeys(const std::string& file, const toml::table& table, const std::string& context,
               const std::set<std::string>& allowed);
std::string GetString(const std::string& file, const toml::table& table, const std::string& key,
                      const std::string& context, bool required, const std::string& fallback = "");
double GetNumber(const std::string& file, const toml::table& table, const std::string& key,
                 const std::string& context, bool required, double fallback = 0.0);
std::int64_t GetInteger(const std::string& file, const toml::table& table, const std::string& key,
                        const std::string& context, bool required, std::int64_t fallback = 0);
// "a", "b" or "c": the allowed names in an error message.
std::string QuotedAlternatives(const std::vector<std::string>& names);
// A string key that must name one of `choices` ({name, value} pairs): the
// value of the name given, or of `fallback` when the key is absent. Otherwise a
// UserError at the key: expected "a", "b" or "c", got "x".
template <class T>
T GetChoice(const std::string& file, const toml::table& table, const std::string& key,
            const std::string& context, const std::string& fallback,
            std::initializer_list<std::pair<const char*, T>> choices) {
  const std::string given = GetString(file, table, key, context, false, fallback);
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) {
    if (given == name) return value;
    names.emplace_back(name);
  }
  throw UserError(Where(file, *table.get(key)), context + key,
                  "expected " + QuotedAlternatives(names) + ", got \"" + given + "\"");
}
// The same for an enum with a names table (core/enum_names.h): one of its
// names, `fallback` when the key is absent.
template <NamedEnum E>
E GetChoice(const std::string& file, const toml::table& table, const std::string& key,
            const std::string& context, E fallback) {
  const auto names = EnumNames(fallback);
  const std::string given =
      GetString(file, table, key, context, false, EnumToName(names, fallback));
  if (const auto value = EnumFromName(names, given)) return *value;
  throw UserError(
      Where(file, *table.get(key)), context + key,
      "expected " + QuotedAlternatives(EnumNameList(names)) + ", got \"" + given + "\"");
}
// A number, boolean or string leaf as a ParameterValue (NaN and other types refused).
ParameterValue LeafValue(const std::string& file, const std::string& key, const toml::node& node);
// The tables of the array of tables `name` of `root` ([[name]]), none when
// it is absent, each with its context "name[i].". UserError for a value that
// is no array, or an entry that is no table.
struct ContextTable {
  const toml::table* table;
  std::string context;
};
std::vector<ContextTable> ArrayOfTables(const std::string& file, const toml::table& root,
                                        const std::string& name);
// `set = { "a.b" = 1, ... }` as assignments.
std::vector<Assignment> InlineAssignments(const std::string& file, const toml::node& node,
                                          const std::string& context);

}  // namespace railopt::runner
