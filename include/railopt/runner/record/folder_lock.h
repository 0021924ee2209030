// One writer per study folder: an exclusive flock(2) on DIR/.railopt.lock held
// for the life of the object. The kernel drops it when the process ends, however
// it ends, so a SIGKILL leaves no stale lock. The holder's pid is written into
// the file, for the message of the writer that is refused. Readers (`cases`,
// `report`) take no lock: SQLite's WAL lets them read while a study runs.
#pragma once

#include <string>

namespace railopt::runner {

class FolderLock {
 public:
  // Creates the folder's lock file if needed and takes the lock. Throws
  // UserError (exit 2) naming the folder and the pid that holds it.
  explicit FolderLock(const std::string& directory);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// Whether a process holds DIR's lock (a study runs in it), found without
// taking the lock: a reader that took it even for a moment could refuse a run
// starting at that moment. Linux: the kernel's table of locks (/proc/locks);
// elsewhere, or when that cannot be read, whether the pid written in the lock
// file is alive. False without a lock file.
bool FolderLockHeld(const std::string& directory);

}  // namespace railopt::runner
