#include <railopt/runner/record/folder_lock.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <railopt/core/error.h>

namespace railopt::runner {

FolderLock::FolderLock(const std::string& directory) {
  const std::string path = (std::filesystem::path(directory) / ".railopt.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw UserError(
        SourceLocation{directory, 0}, "",
        "cannot open the study folder's lock file " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    const std::string holder = n > 0 ? std::string(pid, static_cast<size_t>(n)) : "unknown";
    if (why == EWOULDBLOCK)
      throw UserError(SourceLocation{directory, 0}, "",
                      "this study folder is in use by another railopt (pid " + holder +
                          "): one run or resume writes a folder at a time; wait for it to end "
                          "or stop it (cases and report may read meanwhile)");
    throw UserError(SourceLocation{directory, 0}, "",
                    "cannot lock the study folder: " + std::string(std::strerror(why)));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid: only the refusal message loses it.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

namespace {

std::string LockPath(const std::string& directory) {
  return (std::filesystem::path(directory) / ".railopt.lock").string();
}

// /proc/locks lines: "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF" (the
// device's major and minor in hex, the inode in decimal). nullopt: no table.
std::optional<bool> LockInKernelTable(const struct stat& file) {
  std::ifstream table("/proc/locks");
  if (!table) return std::nullopt;
  char device[64];
  std::snprintf(device, sizeof device, "%02x:%02x:%llu", major(file.st_dev), minor(file.st_dev),
                static_cast<unsigned long long>(file.st_ino));
  std::string line;
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::string number, type, mode, access, pid, where;
    fields >> number >> type;
    if (type == "->") fields >> type;  // a waiter, listed under the holder
    fields >> mode >> access >> pid >> where;
    if (type == "FLOCK" && access == "WRITE" && where == device) return true;
  }
  return false;
}

}  // namespace

bool FolderLockHeld(const std::string& directory) {
  const std::string path = LockPath(directory);
  struct stat file {};
  if (::stat(path.c_str(), &file) != 0) return false;
  if (const auto held = LockInKernelTable(file)) return *held;
  std::ifstream in(path);
  long pid = 0;
  if (!(in >> pid) || pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace railopt::runner
