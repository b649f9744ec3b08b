// A tiny real campaign (N = 100, two Bo sharing one settled column, ~2 s), run to its end once for
// every test that damages its files or runs it on a full disk (test_store_damage.cpp,
// test_store_full_disk.cpp). ctest runs each test in its own process: the finished campaign is kept
// in tiny_campaign_<key>/ under the tests' working directory (the build tree), named by the size and
// time of the talus binary (a new build makes it again), made by the first process that needs it
// while the others wait on a flock. Tests copy it; none writes into it.
#pragma once
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "talus_exec.hpp"

namespace talus_test {

inline const char* kTinyCampaign =
    "name: tiny-test\n"
    "defaults:\n"
    "  particles: 100\n"
    "  dt_factor: 0.03\n"
    "  settle_rest_velocity: 0.01\n"
    "  rest_velocity: 0.05\n"
    "  quiet_tff: 1\n"
    "  max_tff: 30\n"
    "grid:\n"
    "  bo: [0, 5]\n";

// `talus run` of the campaign c.yaml into the store s.h5, in the working directory given to run_talus.
inline std::vector<std::string> tiny_run_args() {
  return {"run", "c.yaml", "--store", "s.h5", "--jobs", "1", "--threads", "1", "--checkpoint-minutes", "0"};
}

// The folder of the finished campaign: c.yaml, s.h5, s.d/ (run files, settled column), s.log.
inline std::filesystem::path tiny_campaign_done() {
  namespace fs = std::filesystem;
  struct stat st {};
  ::stat(TALUS_BIN, &st);
  const std::string key = std::to_string(st.st_size) + "_" + std::to_string(st.st_mtim.tv_sec) + "_" +
                          std::to_string(st.st_mtim.tv_nsec);
  const fs::path dir = fs::current_path() / ("tiny_campaign_" + key);
  const int fd = ::open("tiny_campaign.lock", O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd >= 0) ::flock(fd, LOCK_EX);
  if (!fs::exists(dir / "done")) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::current_path(), ec))  // those of older builds
      if (e.path().filename().string().rfind("tiny_campaign_", 0) == 0 && e.is_directory()) fs::remove_all(e.path(), ec);
    const fs::path tmp = dir.string() + ".tmp";
    fs::create_directories(tmp);
    std::ofstream(tmp / "c.yaml") << kTinyCampaign;
    Exec e = run_talus(tiny_run_args(), tmp.string());
    EXPECT_EQ(e.rc, 0) << e.out << e.err;
    if (e.rc == 0) {
      std::ofstream(tmp / "done") << "finished\n";
      fs::rename(tmp, dir);
    }
  }
  if (fd >= 0) ::close(fd);  // (drops the flock)
  return dir;
}

}  // namespace talus_test
