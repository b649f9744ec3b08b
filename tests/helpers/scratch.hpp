// Scratch directories of one test file: <tmp>/talus_test_<tag>_<pid>/<name>, made fresh on request and
// removed at exit with the talus_exec_<pid> output directory (talus_exec.hpp), unless a test failed
// (then they are kept to look at); and the file helpers of the tests that write in them.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace talus_test {

class Scratch {
 public:
  // (GetInstance() first: gtest's UnitTest is a function-local static, so making it before this object
  // destroys it after; a Scratch of a file linked before any TEST otherwise asks a destroyed UnitTest.)
  explicit Scratch(const std::string& tag)
      : root_((::testing::UnitTest::GetInstance(), std::filesystem::temp_directory_path()) /
              ("talus_test_" + tag + "_" + std::to_string(::getpid()))) {}
  ~Scratch() {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
    std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("talus_exec_" + std::to_string(::getpid())),
                                ec);
  }
  // An empty directory `name` under the root (emptied if it exists).
  std::filesystem::path fresh_dir(const std::string& name) const {
    const std::filesystem::path d = root_ / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }

 private:
  std::filesystem::path root_;
};

// The whole content of a file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Replaces the content of a file with `bytes`.
inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size()));
}

// Every file and folder under `d`, as paths relative to it.
inline std::set<std::string> tree(const std::filesystem::path& d) {
  std::set<std::string> s;
  for (const auto& e : std::filesystem::recursive_directory_iterator(d))
    s.insert(std::filesystem::relative(e.path(), d).string());
  return s;
}

}  // namespace talus_test
