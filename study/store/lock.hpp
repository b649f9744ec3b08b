// One runner per store. The runner holds two exclusive flock(2)s: one on <store>.lock, which also
// carries who holds it (pid, host, start time), and one on the store's folder <store>.d itself. A
// file can be deleted while it is locked, and a second runner would then lock a new file of the
// same name; the folder cannot be deleted without deleting the run files in it, so its lock holds
// as long as there is anything to protect. The kernel drops both locks when the holder ends in any
// way (exit, crash, SIGKILL), so a stale lock never blocks a resume. On a filesystem that refuses
// locks on folders (some network filesystems) the lock file alone serves, as before.
#pragma once
#include <optional>
#include <stdexcept>
#include <string>

#include "study/common/ending.hpp"

namespace talus {

// Thrown when another process holds the lock; what() says who and what to do.
struct LockBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StoreLock {
 public:
  // Takes the lock on `lock_path` (creating the file), and on the folder `folder` when given (created
  // if missing), or throws LockBusy naming the holder (its pid, host and start time, which the holder
  // writes into the lock file) for `store_path`.
  StoreLock(const std::string& lock_path, const std::string& store_path, const std::string& folder = "");
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

  // If the lock file was removed or replaced since it was taken, takes a new one at the same path
  // (so `talus status` names the holder again); the folder's lock never lapsed. Best effort.
  void refresh();
  // True when the folder's lock is held (false: the filesystem refused to lock a folder).
  bool holds_folder() const { return dir_fd_ >= 0; }

 private:
  void write_holder();
  std::string lock_path_;
  int fd_ = -1;
  int dir_fd_ = -1;
};

// A lock file opened read-write (created if missing), never through a symbolic link and only when it
// is a regular file: the fd, or -1 with errno (ELOOP: a link, EINVAL: not a regular file); and the
// message for that errno.
int open_lock_file(const std::string& path);
std::string lock_open_error(const std::string& path, int e);

// True when some process holds the lock on `lock_path` (does not create the file), or on `folder`
// when given.
bool lock_is_held(const std::string& lock_path, const std::string& folder = "");
// What the holder wrote into the lock file ("pid 123 on host since 2026-...Z"), or "".
std::string lock_holder(const std::string& lock_path);

// Takes the store's lock (its lock file and its folder) into `lock`; false after saying on `io` who holds it.
bool lock_or_report(std::optional<StoreLock>& lock, const std::string& lock_path, const std::string& store,
                    const std::string& folder, const Console& io);

}  // namespace talus
