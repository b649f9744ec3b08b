// `talus simulate` as a user runs it (the real binary): --out is checked before any work (an empty
// path, a directory, a missing or unwritable folder: exit 2, nothing written), an existing file is kept
// unless --force, Ctrl-C keeps a checkpoint that the same command resumes to the same bits as a run
// never stopped; `talus status` and `talus summary` read the run file; every run file and store says
// which build, host and date wrote it, as `talus --version` does; talus picks libgomp's wait policy.
#include <signal.h>
#include <unistd.h>

#include <H5Cpp.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/store/provenance.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "study/common/wait_policy.hpp"
#include "scratch.hpp"
#include "same_bits.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::run_talus;
using talus_test::same_bits;
using talus_test::tree;

namespace {

const talus_test::Scratch scratch("simulate");

// A small, quick collapse: 60 grains, the resume tests' settings.
std::vector<std::string> simulate_args(const fs::path& out) {
  return {"simulate", "--set", "particles=60", "--set", "dt_factor=0.03", "--set", "settle_rest_velocity=0.01",
          "--set", "rest_velocity=0.05", "--set", "quiet_tff=1", "--set", "max_tff=30", "--set", "bo=5",
          "--threads", "1", "--out", out.string()};
}

std::string root_attribute(const fs::path& file, const std::string& name, const std::string& group = "/") {
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  H5::Group g = f.openGroup(group);
  H5::Attribute a = g.openAttribute(name);
  std::string v;
  a.read(a.getStrType(), v);
  return v;
}


}  // namespace

TEST(Simulate, OutIsCheckedBeforeAnyWork) {
  const fs::path d = scratch.fresh_dir("out-checks");
  fs::create_directories(d / "sub");
  const auto before = tree(d);
  const struct {
    std::string out, why;
  } cases[] = {{"", "is empty"},
               {".", "is a directory"},
               {(d / "sub").string(), "is a directory"},
               {(d / "sub").string() + "/", "is a directory"},
               {(d / "missing" / "run.h5").string(), "no directory " + (d / "missing").string()},
               {"/proc/talus-test-run.h5", "cannot write in /proc"}};
  for (const auto& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    // 10 000 grains: were the run started, it would take minutes
    auto r = run_talus({"simulate", "--set", "particles=10000", "--out", c.out}, d.string());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.rc, 2) << "--out '" << c.out << "': " << r.out << r.err;
    EXPECT_NE(r.err.find("simulate --out " + c.out + ": " + c.why), std::string::npos) << r.err;
    EXPECT_LT(s, 10.0) << "refused before the run";
  }
  EXPECT_EQ(tree(d), before) << "a refused --out writes nothing";
}

TEST(Simulate, AnExistingFileIsKeptUnlessForce) {
  const fs::path d = scratch.fresh_dir("force");
  const fs::path out = d / "one.h5";
  std::ofstream(out) << "mine";
  auto r = run_talus(simulate_args(out), d.string());
  EXPECT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("the file exists: give --force to overwrite it"), std::string::npos) << r.err;
  EXPECT_EQ(talus_test::slurp(out.string()), "mine");
  EXPECT_EQ(tree(d), std::set<std::string>{"one.h5"});

  auto args = simulate_args(out);
  args.push_back("--force");
  r = run_talus(args, d.string());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  RunRecord rec = read_run_file(out.string());
  EXPECT_EQ(rec.engine.particles, 60);
  EXPECT_EQ(tree(d), std::set<std::string>{"one.h5"}) << "no checkpoint left once the run file is written";

  // status and summary read the run file
  auto st = run_talus({"status", out.string()});
  EXPECT_EQ(st.rc, 0) << st.err;
  EXPECT_NE(st.out.find("run file " + out.string() + ": run " + rec.run_id + " (N = 60"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find(": " + std::string(status_word(rec.status)) + " ("), std::string::npos) << st.out;
  auto sum = run_talus({"summary", out.string(), "--format", "csv"});
  EXPECT_EQ(sum.rc, 0) << sum.err;
  EXPECT_EQ(sum.out.rfind("run_id,status,", 0), 0u) << sum.out;
  EXPECT_NE(sum.out.find("\n" + rec.run_id + "," + status_word(rec.status) + ",5,"), std::string::npos) << sum.out;
  auto table = run_talus({"summary", out.string()});
  EXPECT_NE(table.out.find("run file " + out.string()), std::string::npos) << table.out;
  // a file that is neither a store nor a run file is still refused
  std::ofstream(d / "junk.h5") << "junk";
  EXPECT_EQ(run_talus({"status", (d / "junk.h5").string()}).rc, 2);
  EXPECT_EQ(run_talus({"summary", (d / "junk.h5").string()}).rc, 2);
}

TEST(Simulate, CtrlCKeepsACheckpointThatTheSameCommandResumesBitwise) {
  const fs::path d = scratch.fresh_dir("ctrl-c");
  const fs::path ref = d / "ref.h5", out = d / "stopped.h5";
  auto r = run_talus(simulate_args(ref), d.string());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const RunRecord want = read_run_file(ref.string());

  // Stopped as soon as its first checkpoint is on disk (written at the first tick of the run).
  const std::string o1 = (d / "o1").string(), e1 = (d / "e1").string();
  const fs::path ckpt = out.string() + ".ckpt";
  pid_t pid = talus_test::spawn_talus(simulate_args(out), d.string(), o1, e1);
  for (int i = 0; i < 4000 && !fs::exists(ckpt); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // (talus ran itself again to set its wait policy: it keeps its name for ps, top and pgrep)
  EXPECT_EQ(talus_test::slurp("/proc/" + std::to_string(pid) + "/comm"), "talus\n");
  ::kill(pid, SIGINT);
  auto stopped = talus_test::wait_talus(pid, o1, e1);
  ASSERT_EQ(stopped.rc, 130) << "the run ended before Ctrl-C: " << stopped.out << stopped.err;
  EXPECT_NE(stopped.err.find("checkpoint kept in " + ckpt.string() + ": the same command resumes"), std::string::npos)
      << stopped.err;
  EXPECT_TRUE(fs::exists(ckpt));
  EXPECT_FALSE(fs::exists(out));

  r = run_talus(simulate_args(out), d.string());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("resumed from its checkpoint"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(ckpt));
  const RunRecord got = read_run_file(out.string());
  EXPECT_EQ(got.run_id, want.run_id);
  EXPECT_EQ(got.result.steps, want.result.steps);
  EXPECT_EQ(got.result.settle_steps, want.result.settle_steps);
  EXPECT_TRUE(same_bits(got.result.eta, want.result.eta));
  EXPECT_TRUE(same_bits(got.result.phi, want.result.phi));
  EXPECT_TRUE(same_bits(got.result.t_end, want.result.t_end));
  ASSERT_EQ(got.result.deposit.x.size(), want.result.deposit.x.size());
  for (std::size_t k = 0; k < got.result.deposit.x.size(); ++k) {
    EXPECT_TRUE(same_bits(got.result.deposit.x[k], want.result.deposit.x[k])) << k;
    EXPECT_TRUE(same_bits(got.result.deposit.z[k], want.result.deposit.z[k])) << k;
  }
}

TEST(Simulate, DefaultThreadsFollowTheReadme) {
  const fs::path d = scratch.fresh_dir("threads");
  auto args = simulate_args(d / "one.h5");
  args.erase(args.end() - 4, args.end() - 2);  // no --threads
  auto r = run_talus(args, d.string());
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 thread(s) (README \"Threads\": every core, one below 500 grains)"), std::string::npos)
      << r.out;
  EXPECT_EQ(read_run_file((d / "one.h5").string()).threads, 1);
}

// Provenance: the build's version (git describe at build time), compiler and flags, the host and the
// date, in every run file (at its root and in its run's group, which the store copies) and store.
TEST(Provenance, RunFilesAndStoresSayWhatBuildWroteThem) {
  auto v = run_talus({"--version"});
  EXPECT_EQ(v.rc, 0);
  EXPECT_EQ(v.out.rfind("talus " + talus_version() + "\ncompiler: ", 0), 0u) << v.out;
  EXPECT_NE(talus_version().find("(git "), std::string::npos);

  const fs::path d = scratch.fresh_dir("provenance");
  const fs::path out = d / "one.h5";
  ASSERT_EQ(run_talus(simulate_args(out), d.string()).rc, 0);
  const RunRecord rec = read_run_file(out.string());
  for (const std::string& group : {std::string("/"), "/runs/" + rec.run_id}) {
    EXPECT_EQ(root_attribute(out, "talus_version", group), talus_version()) << group;
    EXPECT_NE(root_attribute(out, "compiler", group).find("GNU"), std::string::npos) << group;
    EXPECT_NE(root_attribute(out, "build_flags", group).find("-ffp-contract=off"), std::string::npos) << group;
    EXPECT_EQ(root_attribute(out, "host", group), host_name()) << group;
    EXPECT_EQ(root_attribute(out, "written", group).size(), std::string("2026-12-13T14:00:00Z").size()) << group;
  }
  // a store: at its root, and in each run it copied
  const StorePaths paths = StorePaths::of((d / "s.h5").string());
  paths.create_dirs();
  CampaignSpec c = parse_campaign("name: prov\ndefaults: {particles: 60}\nruns: [{bo: 5}]\n", "test");
  RunRecord r2 = rec;
  r2.run_id = c.runs[0].id;  // (with its parameters: a run file's id is checked against them)
  r2.engine = c.runs[0].engine;
  r2.analysis = c.runs[0].analysis;
  write_run_file(paths.run_file(r2.run_id), r2);
  regenerate_store(paths, c, compute_fits);
  EXPECT_EQ(root_attribute(paths.store, "talus_version"), talus_version());
  EXPECT_EQ(root_attribute(paths.store, "host"), host_name());
  EXPECT_EQ(root_attribute(paths.store, "talus_version", "/runs/" + r2.run_id), talus_version());
}

// libgomp reads GOMP_SPINCOUNT once, before main(): talus sets it and runs itself again when the user set
// neither it nor OMP_WAIT_POLICY (OMP_DISPLAY_ENV makes libgomp print what it read, at each start).
TEST(WaitPolicy, TalusSetsASafeSpinCountUnlessTheUserChoseOne) {
  auto last_spincount = [](const std::string& err) {
    const std::string key = "GOMP_SPINCOUNT = '";
    const auto at = err.rfind(key);
    if (at == std::string::npos) return std::string("(none)");
    return err.substr(at + key.size(), err.find('\'', at + key.size()) - at - key.size());
  };
  if (::getenv("GOMP_SPINCOUNT") || ::getenv("OMP_WAIT_POLICY"))
    GTEST_SKIP() << "GOMP_SPINCOUNT or OMP_WAIT_POLICY is set: the child would inherit it";
  auto r = run_talus({"--version"}, "", {"OMP_DISPLAY_ENV=verbose"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(last_spincount(r.err), "5000") << r.err;
  r = run_talus({"--version"}, "", {"OMP_DISPLAY_ENV=verbose", "GOMP_SPINCOUNT=123"});
  EXPECT_EQ(last_spincount(r.err), "123") << r.err;
  r = run_talus({"--version"}, "", {"OMP_DISPLAY_ENV=verbose", "OMP_WAIT_POLICY=passive"});
  EXPECT_EQ(last_spincount(r.err), "0") << "passive, as the user asked: " << r.err;
  // what talus bench prints of it
  ::setenv("GOMP_SPINCOUNT", "5000", 1);
  ::setenv("TALUS_CHOSE_GOMP_SPINCOUNT", "1", 1);
  EXPECT_NE(wait_policy_text().find("spins 5000 rounds, then sleeps (GOMP_SPINCOUNT, set by talus"), std::string::npos)
      << wait_policy_text();
  ::unsetenv("TALUS_CHOSE_GOMP_SPINCOUNT");
  EXPECT_EQ(wait_policy_text(), "waiting threads as you set them: GOMP_SPINCOUNT=5000");
  ::unsetenv("GOMP_SPINCOUNT");
}
