#include "study/lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <thread>

#include "study/fsutil.hpp"
#include "study/text.hpp"

namespace talus {


StoreLock::StoreLock(const std::string& lock_path, const std::string& store_path) {
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open lock file " + lock_path + ": " + std::strerror(errno));
  // A `talus status` probing the lock holds it (shared) for microseconds: retry briefly.
  for (int attempt = 0;; ++attempt) {
    if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) break;
    if (errno != EWOULDBLOCK || attempt >= 20) {
      int e = errno;
      ::close(fd_);
      fd_ = -1;
      if (e != EWOULDBLOCK)
        throw std::runtime_error("cannot lock " + lock_path + ": " + std::strerror(e));
      std::string who = lock_holder(lock_path);
      throw LockBusy("store " + store_path + " is in use by another `talus run`" +
                     (who.empty() ? std::string() : " (" + who + ")") +
                     "; wait for it to finish, or stop it (Ctrl-C) and run again to resume. Lock file: " +
                     lock_path);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  std::string who = "pid " + std::to_string(::getpid()) + " on " + host + " since " + now_utc() + "\n";
  if (::ftruncate(fd_, 0) == 0) {
    ssize_t w = ::pwrite(fd_, who.data(), who.size(), 0);
    (void)w;
  }
}

StoreLock::~StoreLock() {
  if (fd_ >= 0) {
    if (::ftruncate(fd_, 0) != 0) { /* the content is informative only */ }
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
}

bool lock_is_held(const std::string& lock_path) {
  int fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);  // closing drops our shared lock if we took it
  return held;
}

std::string lock_holder(const std::string& lock_path) {
  auto s = read_file(lock_path);
  return s ? trim(*s) : std::string();
}

}  // namespace talus
