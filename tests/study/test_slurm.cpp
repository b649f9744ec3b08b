// `talus submit` without SLURM (docs/cluster.md; tests/slurm/ runs it against a real SLURM): --dry-run
// writes the job scripts with the exact task command, bad input exits 2 and submits nothing, and the
// array-task mode (`talus run --task I --tasks M`) runs its share only, skips runs locked by another
// task, leaves the store to `talus collate`, and gives the same bits as `talus run`.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "study/campaign_spec.hpp"
#include "study/fsutil.hpp"
#include "study/lock.hpp"
#include "study/slurm.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::run_talus;
using talus_test::physics_csv;
using talus_test::slurp;

namespace {

const talus_test::Scratch scratch("slurm");

// Two runs of one settled column (Bo 0 and 5), small and short.
const char* kCampaign =
    "name: slurm-test\n"
    "defaults: {particles: 60, dt_factor: 0.03, max_tff: 20}\n"
    "grid:\n"
    "  bo: [0, 5]\n";

fs::path write_campaign(const fs::path& d, const std::string& text = kCampaign, const std::string& name = "c.yaml") {
  fs::path p = d / name;
  std::ofstream(p) << text;
  return p;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(l);
  return v;
}

}  // namespace

TEST(Submit, DryRunWritesTheJobScriptsWithTheTaskCommand) {
  fs::path d = scratch.fresh_dir("dry");
  fs::path c = write_campaign(d);
  fs::path store = d / "out" / "s.h5";
  fs::create_directories(d / "out");
  auto r = run_talus({"submit", c.string(), "--store", store.string(), "--time", "01:00:00", "--setup",
                      "module load hdf5", "--dry-run"},
                     "", {"PATH=/nonexistent-talus-test"});
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 to run in 2 array task(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sbatch --parsable --array=0-1 "), std::string::npos) << r.out;
  const fs::path sd = d / "out" / "s.d" / "slurm";
  std::string array = slurp((sd / "array.sh").string()), collate = slurp((sd / "collate.sh").string());
  EXPECT_EQ(array.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=1\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --time=01:00:00\n"), std::string::npos) << array;
  EXPECT_NE(array.find("\nmodule load hdf5\n"), std::string::npos) << array;
  EXPECT_NE(array.find(" run " + (sd / "campaign-1.yaml").string() + " --store " + store.string() +
                       " --task \"$SLURM_ARRAY_TASK_ID\" --tasks 2 --task-runs " + (sd / "runs-1.txt").string() +
                       " --jobs 1 --threads 1\n"),
            std::string::npos)
      << array;
  EXPECT_NE(collate.find(" collate " + store.string() + "\n"), std::string::npos) << collate;
  EXPECT_EQ(lines(slurp((sd / "runs-1.txt").string())).size(), 2u);
  EXPECT_EQ(slurp((sd / "campaign-1.yaml").string()), kCampaign);
  EXPECT_FALSE(fs::exists(sd / "jobs.txt"));  // nothing was submitted
  EXPECT_TRUE(fs::exists(d / "out" / "s.d" / "campaign.yaml"));
}

TEST(Submit, ListsTheRunsLongestExpectedFirstUnlessListed) {
  // Listed short first: the N = 240 column costs more than 4x the N = 60 one (study/cost_model.hpp), so
  // the array's first task takes it, unless the campaign asks for its own order.
  const std::string text =
      "name: slurm-order\n"
      "defaults: {dt_factor: 0.03, max_tff: 20}\n"
      "runs:\n"
      "  - {particles: 60}\n"
      "  - {particles: 240}\n";
  for (const bool listed : {false, true}) {
    fs::path d = scratch.fresh_dir(listed ? "order-listed" : "order-longest");
    const std::string t = listed ? text + "order: listed\n" : text;
    fs::path c = write_campaign(d, t);
    const CampaignSpec spec = load_campaign(c.string());
    ASSERT_EQ(spec.runs.size(), 2u);
    const std::string small = spec.runs[0].id, big = spec.runs[1].id;
    ASSERT_EQ(spec.runs[1].engine.particles, 240);
    fs::create_directories(d / "out");
    auto r = run_talus({"submit", c.string(), "--store", (d / "out" / "s.h5").string(), "--dry-run"}, "",
                       {"PATH=/nonexistent-talus-test"});
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    const auto ids = lines(slurp((d / "out" / "s.d" / "slurm" / "runs-1.txt").string()));
    std::vector<std::string> runs;
    for (const auto& l : ids)
      if (l[0] != '#') runs.push_back(l);
    ASSERT_EQ(runs.size(), 2u) << slurp((d / "out" / "s.d" / "slurm" / "runs-1.txt").string());
    EXPECT_EQ(runs[0], listed ? small : big);
    EXPECT_EQ(runs[1], listed ? big : small);
  }
}

TEST(Submit, BadInputExits2AndSubmitsNothing) {
  fs::path d = scratch.fresh_dir("bad");
  fs::path c = write_campaign(d);
  const std::string store = (d / "s.h5").string();
  const std::vector<std::string> no_path = {"PATH=/nonexistent-talus-test"};
  auto r = run_talus({"submit", c.string(), "--store", store}, "", no_path);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("sbatch is not on PATH"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("talus run " + c.string()), std::string::npos) << r.err;

  r = run_talus({"submit", c.string(), "--store", store, "--time", "1:2:3:4", "--dry-run"}, "", no_path);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("not a SLURM time limit"), std::string::npos) << r.err;

  r = run_talus({"submit", c.string(), "--store", store, "--threads", "2", "--cpus-per-task", "1", "--dry-run"}, "",
                no_path);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("give --cpus-per-task 2 or more"), std::string::npos) << r.err;

  fs::path bad = write_campaign(d, "name: slurm-test\ngird: {bo: [0, 5]}\n", "bad.yaml");
  r = run_talus({"submit", bad.string(), "--store", store, "--dry-run"}, "", no_path);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(":2: key 'gird'"), std::string::npos) << r.err;

  r = run_talus({"submit", c.string(), "--store", "/proc/talus-test.h5", "--dry-run"}, "", no_path);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("cannot be written"), std::string::npos) << r.err;

  r = run_talus({"run", c.string(), "--store", store, "--task", "2", "--tasks", "2"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("0 <= --task < --tasks"), std::string::npos) << r.err;

  // Nothing written beside the store, by any of them.
  EXPECT_FALSE(fs::exists(d / "s.d"));
  EXPECT_FALSE(fs::exists(d / "s.h5"));
}

TEST(Submit, ArrayTasksRunTheirShareAndMatchALocalRunBitwise) {
  fs::path d = scratch.fresh_dir("tasks");
  fs::path c = write_campaign(d);
  const fs::path a = d / "a" / "s.h5", b = d / "b" / "s.h5";
  fs::create_directories(a.parent_path());
  fs::create_directories(b.parent_path());
  const StorePaths pa = StorePaths::of(a.string());

  // Task 1 of 2 alone: one run, and no store (that is the collate job's).
  auto t1 = run_talus({"run", c.string(), "--store", a.string(), "--task", "1", "--tasks", "2"});
  ASSERT_EQ(t1.rc, 0) << t1.out << t1.err;
  EXPECT_NE(t1.out.find("2 runs in the list, 1 for this task: 0 finished before, 0 running elsewhere, 1 to run"),
            std::string::npos)
      << t1.out;
  EXPECT_EQ(list_files(pa.runs, ".h5").size(), 1u);
  EXPECT_FALSE(fs::exists(a));

  // The other run, from the list a (dry) submission freezes; task 0 of 1 while that run's lock is
  // held (another task runs it): skipped, not run, and talus status counts it as running.
  auto dry = run_talus({"submit", c.string(), "--store", a.string(), "--dry-run"}, "", {"PATH=/nonexistent-talus-test"});
  ASSERT_EQ(dry.rc, 0) << dry.err;
  EXPECT_NE(dry.out.find("1 finished, 1 to run in 1 array task(s)"), std::string::npos) << dry.out;
  std::string other;
  for (const auto& id : lines(slurp(pa.dir + "/slurm/runs-1.txt")))
    if (!fs::exists(pa.run_file(id))) other = id;
  ASSERT_FALSE(other.empty());
  {
    StoreLock held(run_lock_path(pa, other), "run " + other);
    auto t0 = run_talus({"run", c.string(), "--store", a.string(), "--task", "0", "--tasks", "1"});
    ASSERT_EQ(t0.rc, 0) << t0.out << t0.err;
    EXPECT_NE(t0.out.find("run " + other + ": being run elsewhere"), std::string::npos) << t0.out;
    EXPECT_NE(t0.out.find("1 finished before, 1 running elsewhere, 0 to run"), std::string::npos) << t0.out;
    EXPECT_FALSE(fs::exists(pa.run_file(other)));
    auto s = run_talus({"status", a.string()});
    ASSERT_EQ(s.rc, 1) << "a run not finished yet (README): " << s.err;
    EXPECT_NE(s.out.find("2 runs: "), std::string::npos) << s.out;
    EXPECT_NE(s.out.find(" 0 failed, 1 running, 0 pending"), std::string::npos) << s.out;
    EXPECT_NE(s.out.find("runner: talus submit's array tasks (1 run(s) locked)"), std::string::npos) << s.out;
  }
  // Released: the task runs it now; then collate, and compare with a plain talus run.
  auto t0 = run_talus({"run", c.string(), "--store", a.string(), "--task", "0", "--tasks", "1"});
  ASSERT_EQ(t0.rc, 0) << t0.out << t0.err;
  EXPECT_TRUE(fs::exists(pa.run_file(other)));
  EXPECT_FALSE(fs::exists(a));
  auto col = run_talus({"collate", a.string()});
  ASSERT_EQ(col.rc, 0) << col.err;
  EXPECT_NE(col.out.find("collated 2 run file(s)"), std::string::npos) << col.out;

  auto local = run_talus({"run", c.string(), "--store", b.string()});
  ASSERT_EQ(local.rc, 0) << local.out << local.err;
  std::string ca = physics_csv(a), cb = physics_csv(b);
  EXPECT_EQ(lines(ca).size(), 3u) << ca;
  EXPECT_EQ(ca, cb);

  // Every run done: a new submission has nothing to do.
  auto again = run_talus({"submit", c.string(), "--store", a.string(), "--dry-run"}, "",
                         {"PATH=/nonexistent-talus-test"});
  EXPECT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.out.find("all 2 runs are finished"), std::string::npos) << again.out;
}

// The site's options (--account, --mem, --qos, --constraint, --sbatch) become #SBATCH lines of both job
// scripts, all of them before the first command (sbatch stops reading #SBATCH lines there); the set-up
// lines come before any work, and before `set -u` (module scripts read unset variables).
TEST(Submit, SiteOptionsAreSbatchLinesAndSetUpComesBeforeTheWork) {
  fs::path d = scratch.fresh_dir("site");
  fs::path c = write_campaign(d);
  const std::string store = (d / "s.h5").string();
  auto r = run_talus({"submit", c.string(), "--store", store, "--account", "proj42", "--mem", "4G", "--qos", "long",
                      "--constraint", "avx512&ib", "--sbatch", "mail-type=END", "--sbatch=--gres=gpu:1", "--sbatch",
                      "#SBATCH --exclusive", "--setup", "module load hdf5", "--setup", "source env.sh", "--dry-run"},
                     "", {"PATH=/nonexistent-talus-test"});
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const fs::path sd = d / "s.d" / "slurm";
  for (const auto& name : {"array.sh", "collate.sh"}) {
    const std::string script = slurp((sd / name).string());
    const std::vector<std::string> l = lines(script);
    auto at = [&](const std::string& line) {
      for (std::size_t i = 0; i < l.size(); ++i)
        if (l[i] == line) return static_cast<int>(i);
      ADD_FAILURE() << "no line '" << line << "' in " << name << ":\n" << script;
      return -1;
    };
    int first_command = -1, last_sbatch = -1;
    for (std::size_t i = 0; i < l.size(); ++i) {
      if (l[i].rfind("#SBATCH ", 0) == 0) last_sbatch = static_cast<int>(i);
      else if (first_command < 0 && l[i][0] != '#') first_command = static_cast<int>(i);
    }
    for (const std::string line : {"#SBATCH --account=proj42", "#SBATCH --mem=4G", "#SBATCH --qos=long",
                                   "#SBATCH --constraint=avx512&ib", "#SBATCH --mail-type=END",
                                   "#SBATCH --gres=gpu:1", "#SBATCH --exclusive"})
      EXPECT_LT(at(line), first_command) << line << " in " << name;
    EXPECT_LT(last_sbatch, first_command) << name;
    const int setup1 = at("module load hdf5"), setup2 = at("source env.sh"), strict = at(l[setup2 + 1]);
    EXPECT_LT(at("cd " + fs::current_path().string()), setup1) << name;
    EXPECT_LT(setup1, setup2);
    EXPECT_NE(l[strict].find("-u"), std::string::npos) << "set -u after the set-up lines: " << l[strict];
    const std::string work = std::string(name) == "array.sh" ? " run " : " collate ";
    int work_line = -1;
    for (std::size_t i = 0; i < l.size(); ++i)
      if (l[i].find(work) != std::string::npos && l[i][0] != '#') work_line = static_cast<int>(i);
    EXPECT_LT(strict, work_line) << name;
    EXPECT_EQ(std::system(("bash -n " + (sd / name).string()).c_str()), 0) << "shell syntax of " << name;
  }
  EXPECT_NE(slurp((sd / "array.sh").string()).find("--account proj42 --mem 4G --qos long"), std::string::npos)
      << "the command line the scripts quote repeats the options";

  // Options that would break the script, or that sbatch would refuse: exit 2, nothing written.
  fs::path d2 = scratch.fresh_dir("site-bad");
  const std::string store2 = (d2 / "s.h5").string();
  for (const auto& [args, why] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--mem", "4 GB"}, "--mem 4 GB: not a SLURM memory size"},
           {{"--mem", "lots"}, "not a SLURM memory size"},
           {{"--account", "a\nb"}, "--account: one line, no newline"},
           {{"--qos", "two words"}, "no blanks in a SLURM qos name"},
           {{"--sbatch", "#SBATCH"}, "an sbatch option"},
           {{"--sbatch", "x\n#SBATCH --y"}, "one line each"}}) {
    std::vector<std::string> a = {"submit", c.string(), "--store", store2, "--dry-run"};
    a.insert(a.end(), args.begin(), args.end());
    auto bad = run_talus(a, "", {"PATH=/nonexistent-talus-test"});
    EXPECT_EQ(bad.rc, 2) << args[0] << " " << args[1];
    EXPECT_NE(bad.err.find(why), std::string::npos) << bad.err;
  }
  EXPECT_FALSE(fs::exists(d2 / "s.d"));
}
