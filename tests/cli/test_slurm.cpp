// `talus submit` without SLURM (docs/cluster.md; tests/slurm/ runs it against a real SLURM): --dry-run
// writes the job scripts with the exact task command, bad input exits 2 and submits nothing, and the
// array-task mode (`talus run --task I --tasks M`) runs its share only, skips runs locked by another
// task, leaves the store to `talus collate`, and gives the same bits as `talus run`.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/lock.hpp"
#include "study/cluster/slurm_store.hpp"
#include "study/common/text.hpp"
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
  // Listed short first: the N = 240 column costs more than 4x the N = 60 one (study/campaign/cost_model.hpp), so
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
           {{"--mem", "4 GB"}, "--mem '4 GB': not a SLURM memory size"},
           {{"--mem", "lots"}, "not a SLURM memory size"},
           {{"--account", "a\nb"}, "--account: holds a newline"},
           {{"--qos", "two words"}, "no blanks in a SLURM qos name"},
           {{"--sbatch", "#SBATCH"}, "an sbatch option"},
           {{"--sbatch", "x\n#SBATCH --y"}, "holds a newline; one line of printable text each"}}) {
    std::vector<std::string> a = {"submit", c.string(), "--store", store2, "--dry-run"};
    a.insert(a.end(), args.begin(), args.end());
    auto bad = run_talus(a, "", {"PATH=/nonexistent-talus-test"});
    EXPECT_EQ(bad.rc, 2) << args[0] << " " << args[1];
    EXPECT_NE(bad.err.find(why), std::string::npos) << bad.err;
  }
  EXPECT_FALSE(fs::exists(d2 / "s.d"));
}

// ---- hostile values: nothing runs from the job scripts that the user did not write ------------------
namespace {

// A folder of fake SLURM clients: sbatch runs the script it is given with bash (array task 0, as
// SLURM would), prints a job id; scontrol knows every partition; squeue and sinfo list nothing.
fs::path fake_slurm(const fs::path& d) {
  const fs::path bin = d / "fakebin";
  fs::create_directories(bin);
  auto put = [&](const std::string& name, const std::string& body) {
    std::ofstream(bin / name) << "#!/bin/bash\n" << body;
    fs::permissions(bin / name, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  };
  put("sbatch",
      "script=\"${@: -1}\"\n"
      "n=$(( $(cat \"$0.count\" 2>/dev/null || echo 0) + 1 )); echo $n > \"$0.count\"\n"
      "echo \"$script\" >> \"$0.scripts\"\n"
      "SLURM_ARRAY_JOB_ID=$n SLURM_ARRAY_TASK_ID=0 SLURM_JOB_ID=$n bash \"$script\" >> \"$0.log\" 2>&1\n"
      "echo $n\n");
  put("scontrol", "exit 0\n");
  put("squeue", "exit 0\n");
  put("sinfo", "exit 0\n");
  return bin;
}

// Every file and folder under `d` whose name holds PWNED (what a hostile value would make).
std::vector<std::string> pwned_under(const fs::path& d) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(d, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name == "PWNED" || name.find("PWNED") == 0) found.push_back(it->path().string());
  }
  return found;
}

// The header line "# Written by `COMMAND` on ..." of a job script, its COMMAND run by bash with `talus`
// a function that prints its words: the words the user would run by pasting it.
std::vector<std::string> run_again_words(const std::string& script, const fs::path& d) {
  const std::string head = "# Written by `";
  const auto b = script.find(head);
  if (b == std::string::npos) return {};
  const auto e = script.find("` on ", b);
  const std::string cmd = script.substr(b + head.size(), e - b - head.size());
  std::ofstream(d / "again.sh") << "talus() { printf '%s\\0' \"$@\"; }\n" << cmd << "\n";
  EXPECT_EQ(std::system(("cd " + d.string() + " && bash again.sh > again.out").c_str()), 0) << cmd;
  std::vector<std::string> words;
  std::string cur;
  for (char c : slurp(d / "again.out")) {
    if (c == '\0') words.push_back(cur), cur.clear();
    else cur += c;
  }
  return words;
}

const char* kOneRun =
    "name: slurm-hostile\n"
    "defaults: {particles: 60, dt_factor: 0.03, max_tff: 20}\n"
    "runs: [{}]\n";

}  // namespace

// Each option of `talus submit` given a value that would run a command from the job scripts: refused
// with exit 2 naming the option (newlines, carriage returns, a partition that is no partition name), and
// nothing written; or quoted as one word, then the scripts pass `bash -n` and run under a fake sbatch
// that executes them, and nothing of the value runs.
TEST(Submit, HostileValuesAreRefusedOrQuotedAndNeverRun) {
  const fs::path d = scratch.fresh_dir("hostile");
  const fs::path bin = fake_slurm(d);
  const std::vector<std::string> env = {"PATH=" + bin.string() + ":/usr/bin:/bin"};
  const fs::path c = write_campaign(d, kOneRun);
  const std::string store = (d / "s.h5").string();
  struct Refused {
    std::vector<std::string> args;
    std::string says;
  };
  const std::string nl = "\ntouch PWNED #";
  const std::vector<Refused> refused = {
      {{"--partition", "debug" + nl}, "--partition $'debug\\x0atouch PWNED #': not a partition name"},
      {{"--partition", "debug;touch PWNED"}, "--partition 'debug;touch PWNED': not a partition name"},
      {{"--partition", "$(touch PWNED)"}, "not a partition name"},
      {{"--partition", "a b"}, "not a partition name"},
      {{"--store", (d / ("x" + nl + ".h5")).string()}, "holds a newline"},
      {{"--store", (d / "x\rtouch PWNED.h5").string()}, "holds a carriage return"},
      {{"--setup", "true" + nl}, "--setup $'true\\x0atouch PWNED #': holds a newline"},
      {{"--account", "a" + nl}, "--account: holds a newline"},
      {{"--qos", "a\rtouch PWNED"}, "--qos: holds a carriage return"},
      {{"--constraint", "a" + nl}, "--constraint: holds a newline"},
      {{"--constraint", "a\x0btouch PWNED"}, "--constraint: holds byte 0x0b"},
      {{"--mem", "4G" + nl}, "not a SLURM memory size"},
      {{"--time", "01:00:00" + nl}, "not a SLURM time limit"},
      {{"--sbatch", "mail-type=END" + nl}, "--sbatch $'mail-type=END\\x0atouch PWNED #': holds a newline"},
      {{"--store", (d / "a b.h5").string()}, "holds a blank, which the job scripts' #SBATCH --output line cannot hold"},
      {{"--store", (d / "a%j.h5").string()}, "holds '%'"},
      {{"--store", (d / "a'b.h5").string()}, "holds ''', which"},
  };
  for (const auto& r : refused) {
    std::vector<std::string> a = {"submit", c.string(), "--store", store};
    a.insert(a.end(), r.args.begin(), r.args.end());
    if (r.args[0] == "--store") a.erase(a.begin() + 2, a.begin() + 4);
    auto e = run_talus(a, d.string(), env);  // (in d: the scripts `cd` there, where a PWNED would be made)
    EXPECT_EQ(e.rc, 2) << r.args[0] << ": " << e.out << e.err;
    EXPECT_NE(e.err.find(r.says), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(bin / "sbatch.count")) << r.args[0] << " was submitted";
  }
  // A campaign whose store: holds a newline, and a working folder that does, with a relative store.
  const fs::path c2 = write_campaign(d, std::string(kOneRun) + "store: \"x\\ntouch PWNED.h5\"\n", "c2.yaml");
  auto e = run_talus({"submit", c2.string()}, d.string(), env);
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("store: $'x\\x0atouch PWNED.h5' of " + c2.string() + ": the store's path"), std::string::npos)
      << e.err;
  const fs::path nlwd = d / ("w" + nl);
  fs::create_directories(nlwd);
  std::ofstream(nlwd / "c.yaml") << kOneRun;
  e = run_talus({"submit", "c.yaml", "--store", "s.h5"}, nlwd.string(), env);
  EXPECT_EQ(e.rc, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("the working folder $'"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(bin / "sbatch.count"));
  EXPECT_FALSE(fs::exists(d / "s.d")) << "a refused submission wrote beside the store";
  EXPECT_EQ(pwned_under(d), std::vector<std::string>{}) << "a refusal ran something";

  // Quoted: a campaign file name, a store path and a working folder full of shell syntax and newlines
  // (the folder only in `cd`: the store is absolute), site options that are comments to bash.
  const std::string evil = "q'\"$(touch PWNED)`touch PWNED`;touch PWNED";
  const fs::path cf = nlwd / ("c" + nl + evil + ".yaml");
  std::ofstream(cf) << kOneRun;
  const fs::path sdir = d / "store$(>PWNED)`>PWNED`;>PWNED&";  // (no blank, quote or %: #SBATCH --output)
  fs::create_directories(sdir);
  const std::string st = (sdir / "s.h5").string();
  const std::vector<std::string> args = {"submit", cf.filename().string(), "--store", st, "--partition", "debug",
                                         "--time", "00:10:00", "--account", "acct$(>PWNED)", "--qos",
                                         "`>PWNED`", "--constraint", "a&b|c;>PWNED", "--mem", "1G",
                                         "--sbatch", "comment=$(touch PWNED)", "--setup", "echo set-up ran",
                                         "--threads", "1", "--cpus-per-task", "1", "--runs-per-task", "1",
                                         "--max-parallel", "2"};
  e = run_talus(args, nlwd.string(), env);
  ASSERT_EQ(e.rc, 0) << e.out << e.err << slurp(bin / "sbatch.log");
  const StorePaths p = StorePaths::of(st);
  const std::string array = slurp(p.dir + "/slurm/array.sh"), collate = slurp(p.dir + "/slurm/collate.sh");
  for (const auto& name : {"array.sh", "collate.sh"})
    EXPECT_EQ(std::system(("bash -n " + shell_quote(p.dir + "/slurm/" + name)).c_str()), 0) << name;
  EXPECT_EQ(lines(slurp(bin / "sbatch.scripts")).size(), 2u) << "both scripts were run by the fake sbatch";
  const std::string log = slurp(bin / "sbatch.log");
  EXPECT_NE(log.find("set-up ran"), std::string::npos) << log;
  EXPECT_EQ(list_files(p.runs, ".h5").size(), 1u) << "the array task ran the run:\n" << log;
  EXPECT_TRUE(fs::exists(st)) << "the collate job made the store:\n" << log;
  EXPECT_EQ(pwned_under(d), std::vector<std::string>{}) << log;
  // The header: each line a comment up to the #SBATCH lines, and its "run again" command gives the
  // user's words back.
  for (const std::string& script : {array, collate}) {
    const auto l = lines(script);
    std::size_t i = 1;
    while (i < l.size() && l[i].rfind("#SBATCH", 0) != 0) {
      EXPECT_EQ(l[i][0], '#') << "header line " << i << " is not a comment: " << l[i];
      ++i;
    }
    const std::vector<std::string> want = {
        "submit", cf.filename().string(), "--store", st, "--partition", "debug", "--time", "00:10:00",
        "--cpus-per-task", "1", "--threads", "1", "--runs-per-task", "1", "--max-parallel", "2", "--setup",
        "echo set-up ran", "--account", "acct$(>PWNED)", "--mem", "1G", "--qos", "`>PWNED`",
        "--constraint", "a&b|c;>PWNED", "--sbatch", "comment=$(touch PWNED)"};
    EXPECT_EQ(run_again_words(script, d), want);
  }
  EXPECT_NE(array.find("\n# Submitted as: sbatch --array=0-0%2 "), std::string::npos) << array;
}

// A store path of over 1 024 bytes: the array script's header is whole, its lines each a comment.
TEST(Submit, LongPathsKeepTheHeaderWhole) {
  fs::path d = scratch.fresh_dir("long");
  fs::path deep = d;
  for (int i = 0; i < 6; ++i) deep /= std::string(200, 'a' + i);
  fs::create_directories(deep);
  const fs::path c = write_campaign(d, kOneRun);
  const std::string store = (deep / "s.h5").string();
  ASSERT_GT(store.size(), 1024u);
  auto r = run_talus({"submit", c.string(), "--store", store, "--dry-run"}, "", {"PATH=/nonexistent-talus-test"});
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const std::string array = slurp(StorePaths::of(store).dir + "/slurm/array.sh");
  EXPECT_NE(array.find("limit (SIGTERM), a task checkpoints its runs; `talus submit"), std::string::npos) << array;
  EXPECT_NE(array.find("` again runs what is left.\n# Submitted as: sbatch --array=0-0 " +
                       StorePaths::of(store).dir + "/slurm/array.sh\n"),
            std::string::npos)
      << array;
}

// A SLURM client that never answers (a hung controller): talus submit and talus status stop waiting
// after TALUS_SLURM_TIMEOUT seconds and say which client hung.
TEST(Submit, AHungSlurmClientIsStoppedWithAMessage) {
  const fs::path d = scratch.fresh_dir("hung");
  const fs::path bin = d / "fakebin";
  fs::create_directories(bin);
  for (const char* name : {"sbatch", "squeue", "scontrol", "sinfo"}) {
    std::ofstream(bin / name) << "#!/bin/bash\nsleep 60 & wait\n";  // (a child too: it is stopped with it)
    fs::permissions(bin / name, fs::perms::owner_all);
  }
  const std::vector<std::string> env = {"PATH=" + bin.string() + ":/usr/bin:/bin", "TALUS_SLURM_TIMEOUT=1"};
  const fs::path c = write_campaign(d, kOneRun);
  const std::string store = (d / "s.h5").string();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_talus({"submit", c.string(), "--store", store, "--partition", "debug"}, "", env);
  EXPECT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot check --partition debug with SLURM (" + (bin / "scontrol").string() +
                       " did not answer within 1 s and was stopped"),
            std::string::npos)
      << r.err;
  r = run_talus({"submit", c.string(), "--store", store}, "", env);
  EXPECT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("sbatch did not answer within 1 s and was stopped (is the SLURM controller up?"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("look with squeue --me before you submit again"), std::string::npos) << r.err;
  std::ofstream(StorePaths::of(store).dir + "/slurm/jobs.txt") << "12 array 1 1 2026-12-25T00:00:00Z\n";
  r = run_talus({"status", store}, "", env);
  EXPECT_NE(r.out.find("slurm: squeue -j 12 failed: " + (bin / "squeue").string() + " did not answer within 1 s"),
            std::string::npos)
      << r.out << r.err;
  // (A loose bound, not a timing measurement: without the timeout each call waits 60 s.)
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 40.0);
}
