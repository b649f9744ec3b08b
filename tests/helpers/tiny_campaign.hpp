// Small real campaigns of the tests that run `talus run`. A campaign folder (campaign file and store) made
// fresh for a test, and the command that runs it; the physics of a store as text. And a tiny campaign
// (N = 100, two Bo sharing one settled column, ~2 s), run to its end once for every test that damages its
// files or runs it on a full disk (test_store_damage.cpp, test_store_full_disk.cpp). ctest runs each test in its own process: the finished campaign is kept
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

#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "talus_exec.hpp"

namespace talus_test {

// A campaign file and its store, in a folder of their own.
struct CampaignDir {
  std::filesystem::path dir, campaign, store;
};
// `dir`/c.yaml holding `text`, and the store `dir`/`store_name`.
inline CampaignDir campaign_dir(const std::filesystem::path& dir, const std::string& text,
                                const std::string& store_name) {
  CampaignDir c{dir, dir / "c.yaml", dir / store_name};
  std::ofstream(c.campaign) << text;
  return c;
}
// `talus run` of it, one thread a run.
inline std::vector<std::string> run_args(const CampaignDir& c, const std::string& jobs = "1",
                                         const std::string& checkpoint_minutes = "0") {
  return {"run", c.campaign.string(), "--store", c.store.string(), "--jobs", jobs, "--threads", "1",
          "--checkpoint-minutes", checkpoint_minutes};
}

// The physics of a store: its summary as CSV, with what is not physics (wall-clock seconds) zeroed.
inline std::string physics_csv(const std::filesystem::path& store) {
  talus::StoreSummary s = talus::read_store_summary(store.string());
  for (auto& r : s.rows) r.wall_s = 0;
  return talus::format_rows(s.rows, talus::TableFormat::Csv);
}

// The head of a tiny campaign's text, up to its defaults' physics: a coarse time step and a loose rest,
// so that a run of `particles` grains ends in a second or two. More defaults may follow it.
inline std::string tiny_campaign_head(const std::string& name, int particles) {
  return "name: " + name + "\ndefaults:\n  particles: " + std::to_string(particles) +
         "\n"
         "  dt_factor: 0.03\n"
         "  settle_rest_velocity: 0.01\n"
         "  rest_velocity: 0.05\n"
         "  quiet_tff: 1\n"
         "  max_tff: 30\n";
}

inline const std::string kTinyCampaign = tiny_campaign_head("tiny-test", 100) + "grid:\n  bo: [0, 5]\n";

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
