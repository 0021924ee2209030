// Where a study named on the command line or in Python is found: a path as
// given, or a bare name ("vehicle") looked up among the studies shipped with
// railopt (docs/cli.md, "Studies by name").
#pragma once

#include <string>
#include <vector>

namespace railopt::runner {

// The folders a bare study name is looked up in, in order: ./studies,
// $RAILOPT_DATA_DIR/studies, PREFIX/share/railopt/studies beside the running
// executable (PREFIX/bin/railopt), and the configured install's
// share/railopt/studies.
std::vector<std::string> StudySearchFolders();

// `name_or_path` when it names a file; else, for a bare name (no folder, with
// or without .toml), the first NAME.toml in StudySearchFolders(); else "".
std::string FindStudyFile(const std::string& name_or_path);

}  // namespace railopt::runner
