// Studies that read data files (ride-test, profile): their [study] table and
// their [[data]] entries, each a table with a `file` (resolved against the study
// file, which must exist) and an optional `name` (default: the file's stem),
// names distinct. Internal to runner/.
#pragma once

#include <toml++/toml.h>
#include <set>
#include <string>
#include <vector>

#include <railopt/runner/study/study_kind.h>

namespace railopt::runner {

// The study file parsed, its top-level keys checked against `keys`, and [study]
// (kind, name, description) read into spec->name (default: the file's stem) and
// spec->title. Throws UserError naming the file, line and key.
toml::table ParseDataStudy(const StudySource& source, const RunOptions& options,
                           const std::set<std::string>& keys, StudySpec* spec);

struct DataEntry {
  const toml::table* table = nullptr;  // the entry, for its other keys
  std::string context;                 // "data[0]."
  std::string file;
  std::string name;
};

// Throws UserError naming the file, line and key: no [[data]], an entry that is
// not a table, a key outside `keys` (which must hold "file" and "name"), a file
// not found, two entries of one name. `kind` words the first error.
std::vector<DataEntry> ParseDataEntries(const std::string& path, const toml::table& root,
                                        const std::string& kind, const std::set<std::string>& keys);

}  // namespace railopt::runner
