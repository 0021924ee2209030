#include <railopt/runner/data/data_entries.h>

#include <filesystem>

#include <railopt/runner/study/study_overrides.h>
#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {

toml::table ParseDataStudy(const StudySource& source, const RunOptions& options,
                           const std::set<std::string>& keys, StudySpec* spec) {
  const std::string& path = source.path;
  toml::table root = ParseStudyRoot(source, options);
  CheckKeys(path, root, "", keys);
  const auto* study = root["study"].as_table();
  if (study == nullptr) throw UserError(SourceLocation{path, 1}, "study", "missing [study] table");
  CheckKeys(path, *study, "study.", {"kind", "name", "description"});
  spec->name =
      GetString(path, *study, "name", "study.", false, std::filesystem::path(path).stem().string());
  spec->title = GetString(path, *study, "description", "study.", false);
  return root;
}

std::vector<DataEntry> ParseDataEntries(const std::string& path, const toml::table& root,
                                        const std::string& kind,
                                        const std::set<std::string>& keys) {
  const auto* entries = root["data"].as_array();
  if (entries == nullptr || entries->empty()) {
    throw UserError(SourceLocation{path, 0}, "data", "a " + kind + " study needs [[data]]");
  }
  std::vector<DataEntry> data;
  std::set<std::string> names;
  for (size_t i = 0; i < entries->size(); ++i) {
    DataEntry d;
    d.context = "data[" + std::to_string(i) + "].";
    d.table = (*entries)[i].as_table();
    if (d.table == nullptr)
      throw UserError(Where(path, (*entries)[i]), d.context, "expected a table");
    CheckKeys(path, *d.table, d.context, keys);
    d.file = RelativeTo(path, GetString(path, *d.table, "file", d.context, true));
    if (!std::filesystem::is_regular_file(d.file)) {
      throw UserError(Where(path, *d.table->get("file")), d.context + "file",
                      "file not found: " + d.file);
    }
    d.name = GetString(path, *d.table, "name", d.context, false,
                       std::filesystem::path(d.file).stem().string());
    if (!names.insert(d.name).second) {
      throw UserError(Where(path, *d.table), d.context + "name",
                      "two entries named '" + d.name + "' (give each [[data]] a distinct name)");
    }
    data.push_back(std::move(d));
  }
  return data;
}

}  // namespace railopt::runner
