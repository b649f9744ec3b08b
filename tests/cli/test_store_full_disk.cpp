// A full disk (docs/store.md "A full disk"): a tiny real campaign (tiny_campaign.hpp) is run on a small tmpfs, mounted by
// the test, with only part of the space it needs left free. `talus run` must stop with exit code 75
// and a message naming the file and the space it needs, never crash, never record a run as failed,
// and keep the last good store and checkpoints; once the space is freed, the same command must
// finish the campaign with the same numbers as a run that had room. Tests run as root; where a
// tmpfs cannot be mounted the test says so and is skipped.
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "study/common/atomic_file.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::Exec;
using talus_test::run_talus;
using talus_test::physics_csv;

namespace {

const talus_test::Scratch scratch("full_disk");

const std::vector<std::string> kRun = talus_test::tiny_run_args();

// A tmpfs mounted for the test, unmounted when it ends.
struct Tmpfs {
  fs::path dir;
  std::string why;  // why it could not be mounted ("" when mounted)
  Tmpfs(const fs::path& d, uint64_t bytes) : dir(d) {
    fs::create_directories(d);
    const std::string opts = "size=" + std::to_string(bytes) + ",mode=0755";
    if (::mount("tmpfs", d.c_str(), "tmpfs", 0, opts.c_str()) != 0) why = std::strerror(errno);
  }
  ~Tmpfs() {
    if (why.empty()) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

uint64_t tree_bytes(const fs::path& d) {
  uint64_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file()) n += (e.file_size() + 4095) / 4096 * 4096;
  return n;
}

// The campaign with room to spare: its numbers, and the space its files take.
struct Reference {
  std::string physics;
  uint64_t bytes = 0;
};

const Reference& ref() {
  static const Reference r = [] {
    Reference x;
    const fs::path d = talus_test::tiny_campaign_done();
    x.physics = physics_csv(d / "s.h5");
    x.bytes = tree_bytes(d);
    return x;
  }();
  return r;
}

// Leaves `free` bytes free on the filesystem of `dir` by writing a filler file there.
void fill_leaving(const fs::path& filler, uint64_t free) {
  const uint64_t avail = free_bytes(filler.parent_path().string());
  ASSERT_GT(avail, free);
  std::ofstream out(filler, std::ios::binary);
  const std::string block(4096, '\0');
  for (uint64_t left = (avail - free) / 4096; left > 0; --left) out.write(block.data(), block.size());
  out.close();
  ASSERT_LE(free_bytes(filler.parent_path().string()), free + 4096);
}

class FullDisk : public ::testing::TestWithParam<double> {};

}  // namespace

TEST_P(FullDisk, StopsWithoutLossAndResumesOnceSpaceIsFreed) {
  const Reference& reference = ref();
  ASSERT_GT(reference.bytes, 0u);
  Tmpfs mnt(scratch.fresh_dir("mnt_" + std::to_string(int(GetParam() * 100))), reference.bytes + (2u << 20));
  if (!mnt.why.empty()) GTEST_SKIP() << "cannot mount a tmpfs at " << mnt.dir << " (" << mnt.why
                                     << "): the full-disk test needs root; skipped";
  std::ofstream(mnt.dir / "c.yaml") << talus_test::kTinyCampaign;
  // Less than the campaign's files need: the run must meet a full disk somewhere (which write depends
  // on the fraction: the store at the start, the settled column, a checkpoint, a run file, the store).
  const uint64_t free = uint64_t(GetParam() * double(reference.bytes));
  fill_leaving(mnt.dir / "filler", free);

  Exec full = run_talus(kRun, mnt.dir.string());
  std::printf("with %llu bytes free: %s", (unsigned long long)free, full.err.c_str());
  EXPECT_FALSE(full.signalled) << full.err;
  EXPECT_EQ(full.rc, 75) << full.out << full.err;
  EXPECT_NE(full.err.find("no space left to write "), std::string::npos) << full.err;
  EXPECT_NE(full.err.find(": it needs "), std::string::npos) << full.err;
  EXPECT_NE(full.err.find("run the same command again"), std::string::npos) << full.err;
  // Nothing recorded as failed, and what is there reads.
  const StorePaths paths = StorePaths::of((mnt.dir / "s.h5").string());
  for (const auto& name : list_files(paths.runs, ".h5")) {
    RunRecord r = read_run_file(paths.runs + "/" + name, false);
    EXPECT_NE(r.status, RunStatus::failed) << name << ": " << r.result.failure;
  }
  if (fs::exists(paths.store)) {
    EXPECT_NO_THROW(read_store_summary(paths.store));
  }
  EXPECT_TRUE(list_files(paths.runs, ".tmp").empty());
  EXPECT_TRUE(list_files(paths.checkpoints, ".tmp").empty());

  // The same command, once there is room, finishes the campaign: the same numbers.
  fs::remove(mnt.dir / "filler");
  Exec again = run_talus(kRun, mnt.dir.string());
  EXPECT_EQ(again.rc, 0) << again.out << again.err;
  EXPECT_EQ(physics_csv(mnt.dir / "s.h5"), reference.physics);
}

// Fractions of the space the campaign's files take: the first leaves no room for the first store.
INSTANTIATE_TEST_SUITE_P(FreeFractions, FullDisk, ::testing::Values(0.1, 0.5, 0.85));

TEST(FullDisk, WriteFileAtomicRefusesBeforeWritingAndKeepsTheOldContent) {
  Tmpfs mnt(scratch.fresh_dir("mnt_unit"), 1u << 20);
  if (!mnt.why.empty()) GTEST_SKIP() << "cannot mount a tmpfs at " << mnt.dir << " (" << mnt.why << "); skipped";
  const std::string target = (mnt.dir / "f.bin").string();
  write_file_atomic(target, "old content");
  const std::string big(2u << 20, 'x');  // more than the whole filesystem
  try {
    write_file_atomic(target, big);
    ADD_FAILURE() << "a write larger than the disk succeeded";
  } catch (const NoSpace& e) {
    EXPECT_EQ(e.path, target);
    EXPECT_GE(e.needed, big.size());
    EXPECT_LE(e.free, 1u << 20);
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
  }
  EXPECT_EQ(*read_file(target), "old content");
  EXPECT_EQ(list_files(mnt.dir.string(), ".tmp").size(), 0u);
}
