// What is a result and where talus writes (docs/store.md, "Checksums: damaged files" and "Files beside
// the store"): a store without its folder keeps its runs; a run file without a seal, or whose id is not
// that of its parameters, is no result; a campaign.yaml copied into the folder does not relabel the
// store; links, FIFOs and devices in the store's or an output's place are refused, never followed,
// opened or replaced; two `talus simulate` of one --out do not overwrite each other; a filesystem out
// of inodes is named as such; a read-only store folder is bad input. Each on a copy of the tiny
// campaign (tiny_campaign.hpp), with the real talus binary.
#include <sys/mount.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "study/common/atomic_file.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::Exec;
using talus_test::physics_csv;
using talus_test::run_talus;
using talus_test::slurp;

namespace {

const talus_test::Scratch scratch("integrity");
const std::vector<std::string> kRun = talus_test::tiny_run_args();

// A fresh copy of the finished tiny campaign (c.yaml, s.h5, s.d/, s.log) in its own folder.
fs::path tiny_copy(const std::string& name) {
  const fs::path d = scratch.fresh_dir(name);
  fs::copy(talus_test::tiny_campaign_done(), d, fs::copy_options::recursive);
  return d;
}

std::vector<std::string> run_ids(const fs::path& d) { return list_files((d / "s.d" / "runs").string(), ".h5"); }

// h5py, what a user would forge a run file with: `script` run by Debian's python3 in `d`; false when h5py
// is not there.
bool h5py(const fs::path& d, const std::string& script) {
  if (std::system("/usr/bin/python3 -c 'import h5py' 2>/dev/null") != 0) return false;
  std::ofstream(d / "forge.py") << "import h5py\n" << script;
  EXPECT_EQ(std::system(("cd " + d.string() + " && /usr/bin/python3 forge.py").c_str()), 0) << script;
  return true;
}

// A copy of run file `id` written by h5py (no seal), with `edits` (Python lines on `g`, its run group).
std::string unsealed_copy(const std::string& id, const std::string& edits) {
  return "src = h5py.File('s.d/runs/" + id + ".h5', 'r')\n"
         "dst = h5py.File('forged.h5', 'w')\n"
         "for k, v in src.attrs.items(): dst.attrs[k] = v\n"
         "src.copy('runs', dst)\n"
         "g = dst['runs/" + id + "']\n" + edits + "dst.close()\n";
}

// The store's eta of run `id` ("99"), or its status when it has none ("pending").
std::string eta_of(const fs::path& store, const std::string& id) {
  for (const auto& r : read_store_summary(store.string()).rows)
    if (r.run_id == id) return r.status == RunStatus::pending ? std::string(status_word(r.status)) : std::to_string(int(r.eta));
  return "missing";
}

// A tmpfs mounted for a test, unmounted when it ends.
struct Tmpfs {
  fs::path dir;
  std::string why;
  Tmpfs(const fs::path& d, const std::string& opts) : dir(d) {
    fs::create_directories(d);
    if (::mount("tmpfs", d.c_str(), "tmpfs", 0, opts.c_str()) != 0) why = std::strerror(errno);
  }
  ~Tmpfs() {
    if (why.empty()) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

}  // namespace

// ---- results lost ------------------------------------------------------------------------------------
TEST(StoreIntegrity, AStoreWithoutItsFolderKeepsItsRuns) {
  const fs::path done = talus_test::tiny_campaign_done();
  const std::string physics = physics_csv(done / "s.h5");
  // collate: its runs are written back to run files, the store is the same numbers.
  fs::path d = scratch.fresh_dir("alone");
  fs::copy_file(done / "s.h5", d / "s.h5");
  Exec e = run_talus({"collate", "s.h5"}, d.string());
  ASSERT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_NE(e.out.find("restored 2 run file(s) from the store"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("collated 2 run file(s) into s.h5 (0 pending)"), std::string::npos) << e.out;
  EXPECT_EQ(run_ids(d), run_ids(done));
  EXPECT_EQ(physics_csv(d / "s.h5"), physics);
  // talus run: nothing to run, nothing emptied.
  d = scratch.fresh_dir("alone-run");
  fs::copy_file(done / "s.h5", d / "s.h5");
  fs::copy_file(done / "c.yaml", d / "c.yaml");
  e = run_talus(kRun, d.string());
  ASSERT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_NE(e.out.find("2 runs: 2 finished before, 0 to run"), std::string::npos) << e.out;
  EXPECT_EQ(physics_csv(d / "s.h5"), physics);
  // Dropped only when the user says so.
  d = scratch.fresh_dir("alone-drop");
  fs::copy_file(done / "s.h5", d / "s.h5");
  e = run_talus({"collate", "s.h5", "--drop-missing-runs"}, d.string());
  ASSERT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_NE(e.out.find("collated 0 run file(s) into s.h5 (2 pending)"), std::string::npos) << e.out;
}

// ---- results forged ----------------------------------------------------------------------------------
TEST(StoreIntegrity, AnUnsealedRunFileIsNoResultUnlessAsked) {
  const fs::path d = tiny_copy("unsealed");
  const std::string id = run_ids(d).front().substr(0, 16);
  const std::string physics = physics_csv(d / "s.h5");
  if (!h5py(d, unsealed_copy(id, "g['scalars'].attrs['eta'] = 99.0\n"))) GTEST_SKIP() << "no h5py";
  fs::rename(d / "forged.h5", d / "s.d" / "runs" / (id + ".h5"));
  Exec e = run_talus({"collate", "s.h5"}, d.string());
  EXPECT_EQ(e.rc, 1) << e.out << e.err;
  EXPECT_NE(e.err.find(id + ".h5: not sealed"), std::string::npos) << e.err;
  EXPECT_NE(e.out.find("(1 pending)"), std::string::npos) << e.out;
  EXPECT_EQ(slurp(d / "s.d" / "runs" / (id + ".h5")).substr(1, 3), "HDF") << "left where it was";
  EXPECT_EQ(eta_of(d / "s.h5", id), "pending");
  e = run_talus({"status", "s.h5"}, d.string());
  EXPECT_NE(e.out.find("1 pending"), std::string::npos) << e.out;
  // Asked for: read, with a warning.
  e = run_talus({"collate", "s.h5", "--accept-unsealed"}, d.string());
  EXPECT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_NE(e.err.find("warning: s.d/runs/" + id + ".h5 is not sealed: read because of --accept-unsealed"),
            std::string::npos)
      << e.err;
  EXPECT_EQ(eta_of(d / "s.h5", id), "99");
  // talus run runs it again and writes a sealed file over it: the numbers are the real ones.
  e = run_talus(kRun, d.string());
  EXPECT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_EQ(physics_csv(d / "s.h5"), physics);
}

TEST(StoreIntegrity, ARunFileWhoseIdIsNotItsParametersIsNoResult) {
  const fs::path d = tiny_copy("forged-id");
  const auto ids = run_ids(d);
  const std::string a = ids[0].substr(0, 16), b = ids[1].substr(0, 16);
  // Other parameters under the run's id (read with --accept-unsealed: the id is checked all the same).
  if (!h5py(d, unsealed_copy(a, "g['params'].attrs['particles'] = 999\n"))) GTEST_SKIP() << "no h5py";
  fs::rename(d / "forged.h5", d / "s.d" / "runs" / (a + ".h5"));
  Exec e = run_talus({"collate", "s.h5", "--accept-unsealed"}, d.string());
  EXPECT_EQ(e.rc, 1) << e.out << e.err;
  EXPECT_NE(e.err.find("says it is run " + a + ", but its parameters are those of run "), std::string::npos) << e.err;
  EXPECT_NE(e.out.find("(1 pending)"), std::string::npos) << e.out;
  // A sealed run file of run b under run a's name.
  EXPECT_TRUE(fs::exists(d / "s.d" / "runs" / (a + ".h5"))) << "left where it was";
  fs::copy_file(d / "s.d" / "runs" / (b + ".h5"), d / "s.d" / "runs" / (a + ".h5"), fs::copy_options::overwrite_existing);
  e = run_talus({"collate", "s.h5"}, d.string());
  EXPECT_EQ(e.rc, 1) << e.out << e.err;
  EXPECT_NE(e.err.find("holds run " + b + ", not run " + a), std::string::npos) << e.err;
  EXPECT_NE(e.out.find("collated 1 run file(s) into s.h5 (1 pending)"), std::string::npos) << e.out;
}

TEST(StoreIntegrity, ACampaignTextCopiedIntoTheFolderDoesNotRelabelTheStore) {
  const fs::path d = tiny_copy("relabel");
  const std::string before = slurp(d / "s.h5");
  std::ofstream(d / "s.d" / "campaign.yaml") << talus_test::tiny_campaign_head("other", 100) << "grid:\n  bo: [7]\n";
  Exec e = run_talus({"collate", "s.h5"}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("store s.h5 belongs to campaign 'tiny-test', not 'other'"), std::string::npos) << e.err;
  EXPECT_EQ(slurp(d / "s.h5"), before) << "the store was rewritten";
  // Without the store, its run files tell.
  fs::remove(d / "s.h5");
  e = run_talus({"collate", "s.h5"}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("none of the 2 run file(s) in s.d/runs is one of its runs"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(d / "s.h5"));
  // The real campaign is still the store's.
  e = run_talus(kRun, d.string());
  EXPECT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_NE(e.out.find("2 finished before, 0 to run"), std::string::npos) << e.out;
}

// ---- writes outside its place ---------------------------------------------------------------------------
TEST(StoreIntegrity, LockAndLogLinksAreRefusedNotFollowed) {
  for (const std::string file : {"s.lock", "s.log"}) {
    const fs::path d = tiny_copy("link-" + file);
    std::ofstream(d / "target") << "precious\n";
    fs::remove(d / file);
    fs::create_symlink("target", d / file);
    for (const auto& args : {kRun, std::vector<std::string>{"collate", "s.h5"}}) {
      Exec e = run_talus(args, d.string());
      EXPECT_EQ(e.rc, 2) << args[0] << " " << file << ": " << e.out << e.err;
      EXPECT_NE(e.err.find("the file " + file + " is a symbolic link"), std::string::npos) << e.err;
      EXPECT_EQ(slurp(d / "target"), "precious\n") << args[0] << " wrote through " << file;
    }
  }
  // A hard link is another file too: refused as well.
  for (const std::string file : {"s.lock", "s.log"}) {
    const fs::path d = tiny_copy("hardlink-" + file);
    std::ofstream(d / "target") << "precious\n";
    fs::remove(d / file);
    fs::create_hard_link(d / "target", d / file);
    Exec e = run_talus(kRun, d.string());
    EXPECT_EQ(e.rc, 2) << file << ": " << e.out << e.err;
    EXPECT_NE(e.err.find("the file " + file + " has other hard links"), std::string::npos) << e.err;
    EXPECT_EQ(slurp(d / "target"), "precious\n") << "talus run wrote through the hard link " << file;
  }
  // The lock itself, taken without the checks before it (as the array tasks and talus simulate take it).
  const fs::path d = scratch.fresh_dir("link-lock");
  std::ofstream(d / "target") << "precious\n";
  fs::create_symlink("target", d / "x.lock");
  EXPECT_THROW(StoreLock((d / "x.lock").string(), "x"), std::runtime_error);
  fs::remove(d / "x.lock");
  fs::create_hard_link(d / "target", d / "x.lock");
  EXPECT_THROW(StoreLock((d / "x.lock").string(), "x"), std::runtime_error);
  EXPECT_EQ(slurp(d / "target"), "precious\n");
}

TEST(StoreIntegrity, FifosAreRefusedAndNeverOpened) {
  const fs::path d = tiny_copy("fifo");
  // A FIFO in place of the store: refused, and still there.
  fs::rename(d / "s.h5", d / "real.h5");
  ASSERT_EQ(::mkfifo((d / "s.h5").c_str(), 0644), 0) << std::strerror(errno);
  for (const auto& args : {kRun, std::vector<std::string>{"collate", "s.h5"}}) {
    Exec e = run_talus(args, d.string());
    EXPECT_EQ(e.rc, 2) << args[0] << ": " << e.out << e.err;
    EXPECT_NE(e.err.find("s.h5"), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("is a FIFO (named pipe), not a regular file"), std::string::npos) << e.err;
    EXPECT_TRUE(fs::is_fifo(d / "s.h5")) << args[0] << " replaced the FIFO";
  }
  fs::remove(d / "s.h5");
  fs::rename(d / "real.h5", d / "s.h5");
  // A FIFO as the campaign file.
  ASSERT_EQ(::mkfifo((d / "f.yaml").c_str(), 0644), 0);
  Exec e = run_talus({"run", "f.yaml"}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("f.yaml: the campaign file is a FIFO (named pipe), not a file"), std::string::npos) << e.err;
  // A FIFO in place of a checkpoint (of a run made unfinished): ignored, and the run runs.
  const std::string id = run_ids(d).front().substr(0, 16);
  fs::remove(d / "s.d" / "runs" / (id + ".h5"));
  e = run_talus({"collate", "s.h5", "--drop-missing-runs"}, d.string());  // (else restored from the store)
  ASSERT_EQ(e.rc, 0) << e.out << e.err;
  ASSERT_EQ(::mkfifo((d / "s.d" / "checkpoints" / (id + ".ckpt")).c_str(), 0644), 0);
  e = run_talus(kRun, d.string());
  EXPECT_EQ(e.rc, 0) << e.out << e.err;
  EXPECT_NE(e.out.find("ignoring s.d/checkpoints/" + id + ".ckpt: it is a FIFO (named pipe)"), std::string::npos)
      << e.out;
  EXPECT_TRUE(fs::exists(d / "s.d" / "runs" / (id + ".h5")));
}

TEST(StoreIntegrity, DevicesAreNeverWrittenOver) {
  const fs::path d = scratch.fresh_dir("device");
  const fs::path node = d / "node";
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) GTEST_SKIP() << "cannot mknod: " << std::strerror(errno);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"simulate", "--out", node.string(), "--force", "--set", "particles=60"},
           {"bench", "--trace", node.string(), "--particles", "100", "--steps", "10"}}) {
    Exec e = run_talus(args, d.string());
    EXPECT_EQ(e.rc, 2) << args[0] << ": " << e.out << e.err;
    EXPECT_NE(e.err.find(node.string() + ": is a character device, not a regular file"), std::string::npos) << e.err;
    EXPECT_TRUE(fs::is_character_file(node)) << args[0] << " replaced the device";
  }
  // export needs a run file with snapshots.
  Exec e = run_talus({"simulate", "--out", "snap.h5", "--set", "particles=60", "--set", "snapshots=2", "--set",
                      "max_tff=5", "--threads", "1"},
                     d.string());
  ASSERT_TRUE(e.rc == 0 || e.rc == 1) << e.out << e.err;
  e = run_talus({"export", "snap.h5", "--out", node.string()}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("is a character device, not a regular file"), std::string::npos) << e.err;
  EXPECT_TRUE(fs::is_character_file(node));
}

// ---- paths, and two simulates of one output -----------------------------------------------------------
TEST(StoreIntegrity, SimulateChecksItsOutputBeforeAnyWork) {
  const fs::path d = scratch.fresh_dir("out-checks");
  const std::string long_name = std::string(300, 'a') + ".h5";
  Exec e = run_talus({"simulate", "--out", long_name, "--set", "particles=60"}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("the file name is 303 bytes long; its filesystem allows 255"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("give a name of at most 223 bytes"), std::string::npos) << e.err;
  const std::string near = std::string(240, 'a') + ".h5";  // fits, but its .ckpt and temporaries would not
  e = run_talus({"simulate", "--out", near, "--set", "particles=60"}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  fs::create_directory(d / "x.h5.ckpt");
  e = run_talus({"simulate", "--out", "x.h5", "--set", "particles=60"}, d.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("x.h5.ckpt is a directory, not a regular file"), std::string::npos) << e.err;
  EXPECT_EQ(e.out.find("talus simulate: run"), std::string::npos) << "the run started: " << e.out;
  std::size_t files = 0;
  for (const auto& f : fs::directory_iterator(d)) files += f.is_regular_file();
  EXPECT_EQ(files, 0u) << "something was written";
}

TEST(StoreIntegrity, TwoSimulatesOfOneOutputDoNotOverwriteEachOther) {
  const fs::path d = scratch.fresh_dir("two-simulates");
  {  // The output's lock, held as a running `talus simulate --out same.h5` holds it.
    StoreLock held((d / "same.h5.lock").string(), (d / "same.h5").string());
    Exec e = run_talus({"simulate", "--out", "same.h5", "--force", "--set", "particles=60"}, d.string());
    EXPECT_EQ(e.rc, 2) << e.out << e.err;
    EXPECT_NE(e.err.find("simulate --out same.h5: another talus simulate is writing it (pid "), std::string::npos)
        << e.err;
    EXPECT_FALSE(fs::exists(d / "same.h5"));
  }
  Exec e = run_talus({"simulate", "--out", "same.h5", "--set", "particles=60", "--set", "max_tff=5", "--threads", "1"},
                     d.string());
  EXPECT_TRUE(e.rc == 0 || e.rc == 1) << e.out << e.err;
  EXPECT_TRUE(fs::exists(d / "same.h5"));
  EXPECT_FALSE(fs::exists(d / "same.h5.lock")) << "the lock file is removed at the end";
}

// ---- resources and messages ----------------------------------------------------------------------------
TEST(StoreIntegrity, AFileSystemOutOfInodesIsNamedSo) {
  Tmpfs mnt(scratch.fresh_dir("inodes"), "size=64m,nr_inodes=64,mode=0755");
  if (!mnt.why.empty()) GTEST_SKIP() << "cannot mount a tmpfs (" << mnt.why << "): needs root";
  fs::copy(talus_test::tiny_campaign_done(), mnt.dir, fs::copy_options::recursive);
  for (int i = 0; i < 100000; ++i) {  // every inode left, taken by an empty file
    const int fd = ::open((mnt.dir / (std::to_string(i) + ".f")).c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
    if (fd < 0) break;
    ::close(fd);
  }
  ASSERT_EQ(free_inodes(mnt.dir.string()), 0u);
  Exec e = run_talus({"collate", "s.h5"}, mnt.dir.string());
  EXPECT_EQ(e.rc, 75) << e.out << e.err;
  EXPECT_NE(e.err.find("no space left to write s.h5: its filesystem is out of inodes (no new file can be made there, "
                       "though "),
            std::string::npos)
      << e.err;
  EXPECT_NE(e.err.find("`df -i` shows them"), std::string::npos) << e.err;
}

TEST(StoreIntegrity, CollateOnAReadOnlyFolderIsBadInput) {
  Tmpfs mnt(scratch.fresh_dir("readonly"), "size=64m,mode=0755");
  if (!mnt.why.empty()) GTEST_SKIP() << "cannot mount a tmpfs (" << mnt.why << "): needs root";
  fs::copy(talus_test::tiny_campaign_done(), mnt.dir, fs::copy_options::recursive);
  ASSERT_EQ(::mount("tmpfs", mnt.dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr), 0) << std::strerror(errno);
  Exec e = run_talus({"collate", "s.h5"}, mnt.dir.string());
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("cannot write in the folder "), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("Read-only file system"), std::string::npos) << e.err;
}
