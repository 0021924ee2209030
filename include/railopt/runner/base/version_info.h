// The engine's version, as --version prints it, as every study records it and
// as every --json document carries it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace railopt::runner {

// The layout version of every `--json` document (and of the Python package's
// dictionaries, which are the same documents). Raised when a key disappears or
// changes meaning; new keys do not raise it.
inline constexpr int kJsonFormatVersion = 1;

// "0.2.0": the CMake project version.
std::string VersionNumber();
// `git describe --always --dirty` of the source tree, read at build time
// ("unknown" when built outside a git checkout).
std::string GitRevision();
// "railopt 0.2.0 (9270212)": recorded with every study, printed by --version.
std::string VersionString();

// Adds "railopt_version" and "format_version" to a JSON document (an object).
void StampVersion(nlohmann::json* document);

}  // namespace railopt::runner
