#include "study/fsutil.hpp"

#include <fcntl.h>
#include <sys/stat.h>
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
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace talus {

namespace {
std::runtime_error sys_error(const std::string& what, const std::string& path) {
  return std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}
void fsync_path(const std::string& path, bool directory) {
  int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw sys_error("cannot open", path);
  if (::fsync(fd) != 0) {
    int e = errno;
    ::close(fd);
    errno = e;
    throw sys_error("cannot fsync", path);
  }
  ::close(fd);
}
std::string parent_dir(const std::string& path) {
  fs::path p = fs::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}
}  // namespace

StorePaths StorePaths::of(const std::string& store_path) {
  StorePaths p;
  p.store = store_path;
  fs::path sp(store_path);
  p.stem = sp.extension() == ".h5" ? (sp.parent_path() / sp.stem()).string() : store_path;
  p.dir = p.stem + ".d";
  p.runs = p.dir + "/runs";
  p.checkpoints = p.dir + "/checkpoints";
  p.settled = p.dir + "/settled";
  p.lock = p.stem + ".lock";
  p.log = p.stem + ".log";
  p.store_tmp = store_path + ".tmp";
  p.campaign = p.dir + "/campaign.yaml";
  return p;
}

void StorePaths::create_dirs() const {
  make_dirs(parent_dir(store));
  make_dirs(runs);
  make_dirs(checkpoints);
  make_dirs(settled);
}

void make_dirs(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create directory " + dir + ": " + ec.message());
}

std::string temp_path_for(const std::string& final_path) {
  static std::atomic<uint64_t> counter{0};
  return final_path + "." + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".tmp";
}

void commit_file(const std::string& tmp, const std::string& final_path) {
  fsync_path(tmp, false);
  if (std::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const std::runtime_error e = sys_error("cannot rename " + tmp + " to", final_path);
    remove_file(tmp);  // nothing left behind of a write that did not land
    throw e;
  }
  fsync_path(parent_dir(final_path), true);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  std::string tmp = temp_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw sys_error("cannot create", tmp);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      remove_file(tmp);
      throw sys_error("cannot write", tmp);
    }
  }
  commit_file(tmp, path);
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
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
  static std::string target;
  static long count = 1;
  static long hits = 0;
  static bool parsed = false;
  std::lock_guard<std::mutex> lock(m);
  if (!parsed) {
    parsed = true;
    std::string s = spec;
    auto colon = s.find(':');
    target = s.substr(0, colon);
    if (colon != std::string::npos) count = std::strtol(s.c_str() + colon + 1, nullptr, 10);
  }
  if (target != name) return;
  if (++hits >= count) ::raise(SIGKILL);
}

}  // namespace talus
