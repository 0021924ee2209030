#include <railopt/runner/study/study_kind.h>

#include <toml++/toml.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/study_search.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {

namespace {

// The kind of a study file without [study] kind, and of every model study.
constexpr const char* kSingleEvaluationKind = "evaluate";

using KindRegistry = std::map<std::string, std::unique_ptr<StudyKind>, std::less<>>;

// Filled at static initialization by each kind's registration line
// (RAILOPT_REGISTER_STUDY_KIND in runner/kinds/<kind>/), read afterwards only.
KindRegistry& Registry() {
  static KindRegistry registry;
  return registry;
}

std::string KnownKinds() {
  std::string list;
  for (const auto& name : StudyKindNames()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

}  // namespace

bool RegisterStudyKind(std::unique_ptr<StudyKind> kind) {
  const std::string name(kind->name());
  return Registry().emplace(name, std::move(kind)).second;
}

StudySource ReadStudySource(const std::string& name_or_path) {
  const std::string path = FindStudyFile(name_or_path);
  if (path.empty()) {
    throw UserError(SourceLocation{name_or_path, 0}, "",
                    "file not found (nor a study of that name: docs/cli.md, \"Studies by name\")");
  }
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  if (!file) throw UserError(SourceLocation{path, 0}, "", "cannot read the file");
  return StudySource{path, text.str()};
}

namespace {

// A string of the [study] table, or `fallback` when it is absent.
std::string StudyString(const StudySource& source, const std::string& key,
                        const std::string& fallback) {
  const toml::table root = ParseTomlText(source.text, source.path);
  const auto* study = root["study"].as_table();
  if (study == nullptr) {
    throw UserError(SourceLocation{source.path, 1}, "study", "missing [study] table");
  }
  return GetString(source.path, *study, key, "study.", false, fallback);
}

}  // namespace

std::string StudyKindName(const StudySource& source) {
  return StudyString(source, "kind", kSingleEvaluationKind);
}

const StudyKind* FindStudyKind(std::string_view name) {
  const auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : it->second.get();
}

const StudyKind& StudyKindOf(const StudySource& source) {
  const std::string name = StudyKindName(source);
  if (const StudyKind* kind = FindStudyKind(name)) return *kind;
  throw UserError(SourceLocation{source.path, 0}, "study.kind",
                  "unknown study kind '" + name + "' (known: " + KnownKinds() + ")");
}

const StudyKind& StudyKindOf(const std::string& path) { return StudyKindOf(ReadStudySource(path)); }

const StudyKind& DefaultStudyKind() { return *FindStudyKind(kSingleEvaluationKind); }

std::vector<std::string> StudyKindNames() {
  std::vector<std::string> names;
  for (const auto& [name, kind] : Registry()) names.push_back(name);
  return names;
}

void CheckModelStudyKind(const SourceLocation& where, const std::string& kind) {
  if (kind != kSingleEvaluationKind) {
    throw UserError(
        where, "study.kind",
        std::string("a model study has kind \"") + kSingleEvaluationKind + "\" (or none)");
  }
}

std::unique_ptr<StudySpec> ParseStudy(const StudySource& source, const RunOptions& options) {
  const StudyKind& kind = StudyKindOf(source);
  std::unique_ptr<StudySpec> spec = kind.Parse(source, WithStudyOverrides(source, options));
  spec->kind = &kind;
  spec->source = source;
  spec->description = StudyString(source, "description", "");
  return spec;
}

}  // namespace railopt::runner
