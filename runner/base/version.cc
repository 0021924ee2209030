#include <railopt/runner/base/version_info.h>

#include "version.h"  // generated at build time (runner/base/CMakeLists.txt)

namespace railopt::runner {

std::string VersionNumber() { return generated::kVersion; }

std::string GitRevision() { return generated::kGitRevision; }

std::string VersionString() { return "railopt " + VersionNumber() + " (" + GitRevision() + ")"; }

void StampVersion(nlohmann::json* document) {
  (*document)["railopt_version"] = VersionNumber();
  (*document)["format_version"] = kJsonFormatVersion;
}

}  // namespace railopt::runner
