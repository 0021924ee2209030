#include <railopt/runner/version_info.h>

#include <railopt/runner/version.h>

namespace railopt::runner {

std::string VersionNumber() { return generated::kVersion; }

std::string GitRevision() { return generated::kGitRevision; }

std::string VersionString() { return "railopt " + VersionNumber() + " (" + GitRevision() + ")"; }

void StampVersion(nlohmann::json* document) {
  (*document)["railopt_version"] = VersionNumber();
  (*document)["format_version"] = kJsonFormatVersion;
}

}  // namespace railopt::runner
