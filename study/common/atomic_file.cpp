#include "study/common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace talus {

namespace {
std::string parent_dir(const std::string& path) {
  fs::path p = fs::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}
bool out_of_space(int e) { return e == ENOSPC || e == EDQUOT; }
// The error of a failed system call on `path`: NoSpace when the filesystem is full.
[[noreturn]] void throw_sys_error(const std::string& what, const std::string& path, uint64_t needed = 0) {
  const int e = errno;
  if (out_of_space(e)) throw NoSpace(path, needed, free_bytes(parent_dir(path)));
  throw std::runtime_error(what + " " + path + ": " + std::strerror(e));
}
void fsync_path(const std::string& path, bool directory, uint64_t needed = 0) {
  int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw_sys_error("cannot open", path);
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    errno = e;
    throw_sys_error("cannot fsync", path, needed);
  }
  ::close(fd);
}
}  // namespace

std::string byte_size(uint64_t b) {
  char buf[64];
  if (b >= 10000000) std::snprintf(buf, sizeof buf, "%.1f MB", double(b) / 1e6);
  else if (b >= 10000) std::snprintf(buf, sizeof buf, "%.0f KB", double(b) / 1e3);
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(b));
  return buf;
}

namespace {
// The message of a NoSpace: bytes, or inodes when the filesystem has no new file left to give.
std::string no_space_text(const std::string& p, uint64_t n, uint64_t f, uint64_t inodes) {
  if (inodes == 0)
    return "no space left to write " + p + ": its filesystem is out of inodes (no new file can be made there" +
           (f == UINT64_MAX ? std::string() : ", though " + byte_size(f) + " are free") +
           "; `df -i` shows them): remove files there";
  return "no space left to write " + p + (n ? ": it needs " + byte_size(n) : std::string()) +
         (f == UINT64_MAX ? std::string() : (n ? ", " : ": ") + byte_size(f) + " free on its filesystem");
}
}  // namespace

NoSpace::NoSpace(const std::string& p, uint64_t n, uint64_t f)
    : NoSpace(p, n, f, free_inodes(parent_dir(p))) {}

NoSpace::NoSpace(const std::string& p, uint64_t n, uint64_t f, uint64_t i)
    : std::runtime_error(no_space_text(p, n, f, i)), path(p), needed(n), free(f), inodes(i) {}

uint64_t free_bytes(const std::string& path) {
  struct statvfs st;
  if (::statvfs(path.c_str(), &st) != 0) return UINT64_MAX;  // unknown: let the write itself tell
  return uint64_t(st.f_bavail) * uint64_t(st.f_frsize);
}

uint64_t free_inodes(const std::string& path) {
  struct statvfs st;
  if (::statvfs(path.c_str(), &st) != 0 || st.f_files == 0) return UINT64_MAX;  // unknown, or not counted
  return uint64_t(st.f_favail);
}

void make_dirs(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec && out_of_space(ec.value())) throw NoSpace(dir, 0, free_bytes(parent_dir(dir)));
  if (ec) throw std::runtime_error("cannot create directory " + dir + ": " + ec.message());
}

std::string set_aside(const std::string& path) {
  std::string aside = path + ".corrupt";
  for (int n = 1; file_exists(aside) && n < 1000; ++n) aside = path + ".corrupt." + std::to_string(n);
  return std::rename(path.c_str(), aside.c_str()) == 0 ? aside : std::string();
}

std::string temp_path_for(const std::string& final_path) {
  static std::atomic<uint64_t> counter{0};
  return final_path + "." + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
}

void commit_file(const std::string& tmp, const std::string& final_path) {
  try {
    fsync_path(tmp, false);
  } catch (...) {
    remove_file(tmp);  // nothing left behind of a write that did not land
    throw;
  }
  if (std::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const int e = errno;
    remove_file(tmp);
    errno = e;
    throw_sys_error("cannot rename " + tmp + " to", final_path);
  }
  fsync_path(parent_dir(final_path), true);
}

void write_file_atomic(const std::string& path, const std::string& bytes, const char* kill_before_commit) {
  // The old content stays until the rename: the write needs its own size free, plus a few blocks
  // of slack for the filesystem's own bookkeeping. Checked first, so a full disk costs nothing.
  const uint64_t needed = (uint64_t(bytes.size()) + 4095) / 4096 * 4096 + 8192;
  const std::string dir = parent_dir(path);
  const uint64_t free = free_bytes(dir);
  if (free < needed || free_inodes(dir) == 0) throw NoSpace(path, needed, free);
  const std::string tmp = temp_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_sys_error("cannot create", tmp, needed);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      const int e = errno;
      ::close(fd);
      remove_file(tmp);
      errno = e;
      if (out_of_space(e)) throw NoSpace(path, needed, free_bytes(dir));
      throw_sys_error("cannot write", tmp, needed);
    }
    done += std::size_t(n);
  }
  if (::close(fd) != 0) {
    const int e = errno;
    remove_file(tmp);
    errno = e;
    if (out_of_space(e)) throw NoSpace(path, needed, free_bytes(dir));
    throw_sys_error("cannot write", tmp, needed);
  }
  if (kill_before_commit) kill_point(kill_before_commit);
  try {
    commit_file(tmp, path);
  } catch (const NoSpace&) {
    throw NoSpace(path, needed, free_bytes(dir));  // named by the file meant, not its temporary
  }
}

std::optional<std::string> read_file(const std::string& path) {
  // O_NONBLOCK: a FIFO (or a device) at the path is not read, and opening it does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    errno = EINVAL;
    return std::nullopt;
  }
  std::string out;
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      errno = e;
      return std::nullopt;
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

std::string not_a_regular_file(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return ::lstat(path.c_str(), &st) == 0 ? "is a symbolic link to nothing; remove it" : "";
    return std::string("cannot be read (") + std::strerror(errno) + ")";
  }
  if (S_ISREG(st.st_mode)) return "";
  const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                     : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                     : S_ISBLK(st.st_mode)  ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                                            : "not a file";
  return std::string("is ") + kind + ", not a regular file: talus reads and replaces only regular files; move it "
         "away or give another path";
}

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

void remove_file(const std::string& path) { ::unlink(path.c_str()); }

std::vector<std::string> list_files(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    std::string name = it->path().filename().string();
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void kill_point(const char* name) {
  static const char* spec = std::getenv("TALUS_TEST_KILL");
  if (!spec) return;
  static std::mutex m;
  static std::string target, what = "KILL";
  static long count = 1;
  static long hits = 0;
  static bool parsed = false;
  std::unique_lock<std::mutex> lock(m);
  if (!parsed) {
    parsed = true;
    std::string s = spec;
    auto colon = s.find(':');
    target = s.substr(0, colon);
    if (colon != std::string::npos) {
      count = std::strtol(s.c_str() + colon + 1, nullptr, 10);
      if (auto second = s.find(':', colon + 1); second != std::string::npos) what = s.substr(second + 1);
    }
  }
  if (target != name || ++hits != count) return;
  lock.unlock();
  if (what == "NOMEM") throw std::bad_alloc();  // as an allocation that found no memory
  const int sig = what == "HUP" ? SIGHUP : what == "TERM" ? SIGTERM : what == "INT" ? SIGINT : SIGKILL;
  ::raise(sig);
}

}  // namespace talus
