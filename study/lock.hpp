// One runner per store: an exclusive flock(2) on <store>.lock. The kernel drops the lock when the
// holding process ends in any way (exit, crash, SIGKILL), so a stale lock never blocks a resume.
#pragma once
#include <stdexcept>
#include <string>

namespace talus {

// Thrown when another process holds the lock; what() says who and what to do.
struct LockBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StoreLock {
 public:
  // Takes the lock on `lock_path` (creating the file), or throws LockBusy naming the holder
  // (its pid, host and start time, which the holder writes into the file) for `store_path`.
  StoreLock(const std::string& lock_path, const std::string& store_path);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

 private:
  int fd_ = -1;
};

// True when some process holds the lock on `lock_path` (does not create the file).
bool lock_is_held(const std::string& lock_path);
// What the holder wrote into the lock file ("pid 123 on host since 2026-...Z"), or "".
std::string lock_holder(const std::string& lock_path);

}  // namespace talus
