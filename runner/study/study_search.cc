#include <railopt/runner/study/study_search.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace railopt::runner {
namespace fs = std::filesystem;

std::vector<std::string> StudySearchFolders() {
  std::vector<std::string> folders = {"studies"};
  if (const char* data = std::getenv("RAILOPT_DATA_DIR"); data != nullptr && *data != '\0')
    folders.push_back((fs::path(data) / "studies").string());
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error)
    folders.push_back((exe.parent_path().parent_path() / "share/railopt/studies").string());
  folders.push_back(RAILOPT_INSTALL_DATA_DIR "/studies");
  return folders;
}

std::string FindStudyFile(const std::string& name_or_path) {
  std::error_code error;
  if (fs::is_regular_file(name_or_path, error)) return name_or_path;
  const fs::path name(name_or_path);
  if (name_or_path.empty() || name.has_parent_path()) return "";
  const std::string file = name.extension() == ".toml" ? name_or_path : name_or_path + ".toml";
  for (const auto& folder : StudySearchFolders()) {
    const fs::path candidate = fs::path(folder) / file;
    if (fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
  }
  return "";
}

}  // namespace railopt::runner
