#include <railopt/runner/study/input_files.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <railopt/core/error.h>
#include <railopt/runner/record/recorder.h>

namespace railopt::runner {
namespace {

namespace fs = std::filesystem;

std::string Absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

InputFile Hashed(std::string role, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(SourceLocation{path, 0}, "", "cannot read this input file");
  std::ostringstream text;
  text << in.rdbuf();
  return InputFile{std::move(role), Absolute(path), ContentHash(text.str())};
}

}  // namespace

std::vector<InputFile> StudyInputFiles(const ModelStudy& model_study,
                                       const std::vector<Assignment>& set) {
  std::vector<InputFile> files{Hashed("model study", model_study.path)};
  std::set<std::string> seen{files.front().path};
  // The files the model study's assignments came from: itself and its includes.
  for (const Assignment& a : model_study.assignments) {
    const std::string& file = a.where.file;
    if (file.empty() || file.front() == '<' || !fs::exists(file)) continue;
    if (seen.insert(Absolute(file)).second) files.push_back(Hashed("include", file));
  }
  const ResolvedModel resolved = Resolve(model_study, set);
  for (const ParameterSpec& spec : resolved.parameters.schema().specs()) {
    if (spec.kind != ParameterSpec::Kind::kPath) continue;
    const std::string& path = resolved.parameters.Path(spec.key);
    if (!path.empty() && seen.insert(Absolute(path)).second)
      files.push_back(Hashed(spec.key, path));
  }
  return files;
}

std::string InputFilesJson(const std::vector<InputFile>& files) {
  nlohmann::json list = nlohmann::json::array();
  for (const InputFile& f : files)
    list.push_back({{"role", f.role}, {"path", f.path}, {"hash", f.hash}});
  return list.dump();
}

void CheckInputFilesUnchanged(const std::string& recorded_json, const std::vector<InputFile>& now,
                              const std::string& directory) {
  const nlohmann::json recorded = nlohmann::json::parse(recorded_json, nullptr, false);
  if (!recorded.is_array()) {
    throw UserError(SourceLocation{directory, 0}, "",
                    "the recorded list of input files is unreadable; resume cannot check them");
  }
  auto refuse = [&](const std::string& role, const std::string& path, const std::string& what) {
    throw UserError(SourceLocation{path, 0}, "",
                    "the " + role + " file " + what + " since the run in " + directory +
                        " started; resume needs the same inputs (or `run --overwrite`)");
  };
  std::set<std::string> still_read;
  for (const InputFile& f : now) still_read.insert(f.path);
  for (const auto& entry : recorded) {
    if (!entry.is_object() || !entry.contains("path") || !entry["path"].is_string()) {
      throw UserError(SourceLocation{directory, 0}, "",
                      "the recorded list of input files is damaged; resume cannot check them");
    }
    const std::string path = entry["path"].get<std::string>();
    const std::string role = entry.contains("role") && entry["role"].is_string()
                                 ? entry["role"].get<std::string>()
                                 : "input";
    const auto match =
        std::find_if(now.begin(), now.end(), [&](const InputFile& f) { return f.path == path; });
    if (match == now.end()) refuse(role, path, fs::exists(path) ? "is no longer read" : "vanished");
    const auto hash = entry.find("hash");
    if (hash == entry.end() || *hash != match->hash) refuse(role, path, "changed");
    still_read.erase(path);
  }
  if (!still_read.empty()) {
    const auto added = std::find_if(
        now.begin(), now.end(), [&](const InputFile& f) { return still_read.count(f.path) != 0; });
    refuse(added->role, added->path, "is new");
  }
}

}  // namespace railopt::runner
