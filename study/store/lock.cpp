#include "study/store/lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <thread>

#include "study/common/atomic_file.hpp"
#include "study/common/text.hpp"

namespace talus {

namespace {

// flock(fd, how | LOCK_NB), retried for ~200 ms: a `talus status` probing the lock holds it (shared)
// for microseconds. Returns 0 or the errno of the last try.
int try_flock(int fd, int how) {
  for (int attempt = 0;; ++attempt) {
    if (::flock(fd, how | LOCK_NB) == 0) return 0;
    const int e = errno;
    if (e != EWOULDBLOCK || attempt >= 20) return e;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// A folder lock that the filesystem does not support (NFS refuses flock on a directory): not an error.
bool unsupported(int e) { return e == EBADF || e == EINVAL || e == ENOLCK || e == EOPNOTSUPP || e == ENOTSUP; }

}  // namespace

// The lock file opened for writing, never through a symbolic link (O_NOFOLLOW: a link planted there
// would have Talus empty its target), nor when it has other hard links, and only when it is a regular
// file (O_NONBLOCK: a FIFO does not block the open). -1 with errno set otherwise (ELOOP: a link;
// EMLINK: hard links; EINVAL: not a regular file).
int open_lock_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink > 1) {  // (a hard link: another file too)
    const bool linked = S_ISREG(st.st_mode) && st.st_nlink > 1;
    ::close(fd);
    errno = linked ? EMLINK : EINVAL;
    return -1;
  }
  return fd;
}

std::string lock_open_error(const std::string& path, int e) {
  if (e == ELOOP) return "lock file " + path + " is a symbolic link: talus locks only a regular file of its own; remove the link";
  if (e == EINVAL) return "lock file " + path + " is not a regular file: move it away";
  if (e == EMLINK)
    return "lock file " + path + " has other hard links (it is another file too, which talus would empty): remove it";
  return "cannot open lock file " + path + ": " + std::strerror(e);
}

namespace {

bool same_file(int fd, const std::string& path) {
  struct stat a, b;
  return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

LockBusy busy(const std::string& lock_path, const std::string& store_path, bool folder) {
  std::string who = lock_holder(lock_path);
  return LockBusy("store " + store_path + " is in use by another `talus run`" +
                  (who.empty() ? std::string(folder ? " (which holds its folder; its lock file was removed)" : "")
                               : " (" + who + ")") +
                  "; wait for it to finish, or stop it (Ctrl-C) and run again to resume. Lock file: " + lock_path);
}

}  // namespace

StoreLock::StoreLock(const std::string& lock_path, const std::string& store_path, const std::string& folder)
    : lock_path_(lock_path) {
  // The file: opened, locked, and checked to be still the file at the path (a lock file removed
  // between our open and our flock would otherwise be a lock on nothing).
  for (int tries = 0;; ++tries) {
    fd_ = open_lock_file(lock_path);
    if (fd_ < 0) throw std::runtime_error(lock_open_error(lock_path, errno));
    const int e = try_flock(fd_, LOCK_EX);
    if (e != 0) {
      ::close(fd_);
      fd_ = -1;
      if (e != EWOULDBLOCK) throw std::runtime_error("cannot lock " + lock_path + ": " + std::strerror(e));
      throw busy(lock_path, store_path, false);
    }
    if (same_file(fd_, lock_path) || tries >= 10) break;
    ::close(fd_);
    fd_ = -1;
  }
  if (!folder.empty()) {
    make_dirs(folder);
    dir_fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir_fd_ < 0) {
      const int e = errno;
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("cannot open folder " + folder + ": " + std::strerror(e));
    }
    const int e = try_flock(dir_fd_, LOCK_EX);
    if (e != 0) {
      ::close(dir_fd_);
      dir_fd_ = -1;
      if (!unsupported(e)) {
        ::close(fd_);  // (the lock file we hold is not the holder's: leave its content alone)
        fd_ = -1;
        if (e != EWOULDBLOCK) throw std::runtime_error("cannot lock " + folder + ": " + std::strerror(e));
        throw busy(lock_path, store_path, true);
      }
    }
  }
  write_holder();
}

void StoreLock::write_holder() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  std::string who = "pid " + std::to_string(::getpid()) + " on " + host + " since " + now_utc() + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    ssize_t w = ::pwrite(fd_, who.data(), who.size(), 0);
    (void)w;
  }
}

void StoreLock::refresh() {
  if (fd_ < 0 || same_file(fd_, lock_path_)) return;
  const int fd = open_lock_file(lock_path_);
  if (fd < 0) return;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {  // someone else's (a talus that knows no folder lock)
    ::close(fd);
    return;
  }
  ::close(fd_);
  fd_ = fd;
  write_holder();
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) {
    if (same_file(fd_, lock_path_) && ::ftruncate(fd_, 0) != 0) { /* the content is informative only */ }
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
  if (dir_fd_ >= 0) {
    ::flock(dir_fd_, LOCK_UN);
    ::close(dir_fd_);
  }
}

namespace {
bool held_by_other(const std::string& path, int flags) {
  // (the lock file never through a link; the folder may be one: x.d on another disk)
  const int nofollow = (flags & O_DIRECTORY) ? 0 : O_NOFOLLOW;
  int fd = ::open(path.c_str(), flags | nofollow | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // closing drops our shared lock if we took it
  return held;
}
}  // namespace

bool lock_is_held(const std::string& lock_path, const std::string& folder) {
  return held_by_other(lock_path, O_RDONLY) || (!folder.empty() && held_by_other(folder, O_RDONLY | O_DIRECTORY));
}

std::string lock_holder(const std::string& lock_path) {
  auto s = read_file(lock_path);
  return s ? trim(*s) : std::string();
}

bool lock_or_report(std::optional<StoreLock>& lock, const std::string& lock_path, const std::string& store,
                    const std::string& folder, const Console& io) {
  try {
    lock.emplace(lock_path, store, folder);
    return true;
  } catch (const LockBusy& e) {
    say_error(io, e.what());
    return false;
  } catch (const NoSpace&) {
    throw;
  } catch (const std::runtime_error& e) {  // a lock file that is a link, not a file, or cannot be made
    say_error(io, e.what());
    return false;
  }
}

}  // namespace talus
