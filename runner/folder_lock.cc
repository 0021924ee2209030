#include <railopt/runner/folder_lock.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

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

}  // namespace railopt::runner
