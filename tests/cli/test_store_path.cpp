// `talus run --store PATH` gets the checks that the campaign's `store:` gets (a file ending in .h5 in a
// folder that exists), and a store whose folder cannot be written is bad input (exit 2) found before any
// work, not a run that fails (exit 1). Run through the real binary.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using talus_test::run_talus;
using talus_test::tree;

namespace {

const talus_test::Scratch scratch("store_path");

const char* kCampaign = "name: sp\ndefaults: {particles: 40, dt_factor: 0.03, max_tff: 5}\nruns: [{}]\n";

// talus as the unprivileged user `nobody` when this test runs as root (talus_exec.hpp).
talus_test::Exec run_talus_unprivileged(const std::vector<std::string>& args, const fs::path& cwd) {
  return run_talus(args, cwd.string(), {}, true);
}

}  // namespace

TEST(StorePath, StoreOptionGetsTheChecksOfTheStoreKey) {
  const fs::path d = scratch.fresh_dir("option");
  std::ofstream(d / "c.yaml") << kCampaign;
  fs::create_directories(d / "adir.h5");
  struct Case {
    std::string store, must_say;
  };
  for (const Case& c : std::vector<Case>{
           {"adir.h5", "is a directory"},
           {"missing/x.h5", "the directory 'missing' of the store does not exist; create it with: mkdir -p missing"},
           {"x.hdf5", "does not end in .h5"},
           {".h5", "has no name before .h5"},
           {"", "the store path is empty"},
       }) {
    SCOPED_TRACE(c.store);
    const auto before = tree(d);
    const auto r = run_talus({"run", "c.yaml", "--store", c.store}, d.string());
    EXPECT_EQ(r.rc, 2) << r.err << r.out;
    EXPECT_NE(r.err.find("--store " + c.store + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.must_say), std::string::npos) << r.err;
    EXPECT_EQ(tree(d), before) << "files were written (the missing folder was created?)";
  }
  // The same words as for `store:` in the campaign
  std::ofstream(d / "k.yaml") << "name: sp\nstore: missing2/x.h5\nruns: [{particles: 40, max_tff: 0.01}]\n";
  const auto k = run_talus({"run", "k.yaml"}, d.string());
  EXPECT_EQ(k.rc, 2);
  EXPECT_NE(k.err.find("the directory 'missing2' of the store does not exist; create it with: mkdir -p missing2"),
            std::string::npos)
      << k.err;
}

TEST(StorePath, AReadOnlyStoreFolderIsBadInput) {
  const fs::path d = scratch.fresh_dir("readonly");
  std::ofstream(d / "c.yaml") << kCampaign;
  fs::create_directories(d / "ro");
  fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const auto before = tree(d);
  const auto r = run_talus_unprivileged({"run", "c.yaml", "--store", "ro/x.h5"}, d);
  if (r.rc == 127) GTEST_SKIP() << "talus cannot be started as the user nobody here (" << TALUS_BIN << ")";
  EXPECT_EQ(r.rc, 2) << r.err << r.out;  // (it was 1: the lock file could not be made)
  EXPECT_NE(r.err.find("cannot write in the folder ro (Permission denied)"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(tree(d), before);

  // A store folder that is writable but whose <store>.d/runs is not: the same, before any run.
  fs::permissions(d / "ro", fs::perms::owner_all | fs::perms::group_all | fs::perms::others_all);
  fs::create_directories(d / "ro" / "x.d" / "runs");
  fs::permissions(d / "ro", fs::perms::owner_all | fs::perms::group_all | fs::perms::others_all);
  fs::permissions(d / "ro" / "x.d", fs::perms::owner_all | fs::perms::group_all | fs::perms::others_all);
  fs::permissions(d / "ro" / "x.d" / "runs", fs::perms::owner_read | fs::perms::owner_exec |
                                                 fs::perms::others_read | fs::perms::others_exec);
  const auto runs = run_talus_unprivileged({"run", "c.yaml", "--store", "ro/x.h5"}, d);
  EXPECT_EQ(runs.rc, 2) << runs.err << runs.out;
  EXPECT_NE(runs.err.find("cannot write in the folder ro/x.d/runs"), std::string::npos) << runs.err;
  EXPECT_FALSE(fs::exists(d / "ro" / "x.lock"));
  fs::permissions(d / "ro" / "x.d" / "runs", fs::perms::owner_all);
}
