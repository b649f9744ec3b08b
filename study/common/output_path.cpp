#include "study/common/output_path.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "study/common/atomic_file.hpp"

namespace talus {

std::string check_output_file(const std::string& path, const std::string& example) {
  namespace fs = std::filesystem;
  if (path.empty()) return "is empty (give a file's path, e.g. " + example + ")";
  std::error_code ec;  // (the non-throwing forms: an unreadable path is one more bad path)
  if (path.back() == '/' || fs::is_directory(path, ec))
    return "is a directory (give a file's path, e.g. " + (fs::path(path) / example).lexically_normal().string() + ")";
  const fs::path parent = fs::path(path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  if (!fs::is_directory(dir, ec)) return "no directory " + dir + " (create it, or give another path)";
  // The name, with room for what talus writes beside it (<name>.ckpt, <name>.lock, <name>.<pid>-<n>.tmp).
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const std::size_t name = fs::path(path).filename().string().size();
  if (name_max > kOutputSuffixRoom && name + kOutputSuffixRoom > static_cast<std::size_t>(name_max))
    return "the file name is " + std::to_string(name) + " bytes long; its filesystem allows " +
           std::to_string(name_max) + ", and talus writes files named after it with up to " +
           std::to_string(kOutputSuffixRoom) + " bytes more (.ckpt, .lock, .tmp): give a name of at most " +
           std::to_string(name_max - kOutputSuffixRoom) + " bytes";
  // Written over only when it is a regular file: a device (--out /dev/null), a FIFO or a socket would
  // be replaced by a file, or block the write.
  if (std::string why = not_a_regular_file(path); !why.empty()) return why;
  // A probe file says what access(2) cannot: root ignores permissions, but not a read-only mount.
  const std::string probe = (fs::path(dir) / (".talus-write-test-" + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int e = errno;
    if (e != EEXIST) return "cannot write in " + dir + " (" + std::strerror(e) + "; give a path in a directory you can write)";
  } else {
    ::close(fd);
    ::unlink(probe.c_str());
  }
  return "";
}

}  // namespace talus
