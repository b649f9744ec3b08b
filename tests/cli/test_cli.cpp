// The command line, run as a user runs it (the real binary): bad input exits 2, names the file
// and the line, and writes nothing (an existing store stays byte-for-byte the same); a second
// runner is refused; `talus simulate --set` checks keys and values; summary and status read a store.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <filesystem>
#include <fstream>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::run_talus;
using talus_test::slurp;
using talus_test::tree;

namespace {

const talus_test::Scratch scratch("cli");

const fs::path kMalformed = fs::path(TALUS_SOURCE_DIR) / "tests" / "study" / "campaign" / "malformed";

// A real store to protect: a one-run campaign, its run written by the store code.
void make_store(const fs::path& store_path, const std::string& name) {
  StorePaths paths = StorePaths::of(store_path.string());
  paths.create_dirs();
  CampaignSpec c = parse_campaign("name: " + name + "\ndefaults: {particles: 123}\nruns: [{}]\n", "test");
  ASSERT_EQ(c.runs.size(), 1u);
  RunRecord r;
  r.run_id = c.runs[0].id;
  r.settle_id = settle_id(c.runs[0]);
  r.engine = c.runs[0].engine;
  r.analysis = c.runs[0].analysis;
  r.status = RunStatus::done;
  r.result.outcome = "at_rest";
  r.result.eta = 1.5;
  write_run_file(paths.run_file(r.run_id), r);
  regenerate_store(paths, c, compute_fits);
}

struct Expect {
  int line = -1;
  std::string key, substring;
};
Expect expectation(const fs::path& f) {
  std::ifstream in(f);
  std::string first;
  std::getline(in, first);
  Expect e;
  std::istringstream s(first.substr(std::string("# expect: ").size()));
  s >> e.line >> e.key;
  std::getline(s >> std::ws, e.substring);
  return e;
}

const char* kGoodCampaign =
    "name: cli-test\n"
    "defaults: {particles: 60, dt_factor: 0.03, max_tff: 20}\n"
    "grid:\n"
    "  bo: [0, 5]\n";

}  // namespace

TEST(Cli, MalformedCampaignsExit2AndWriteNothing) {
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(kMalformed))
    if (f.path().extension() == ".yaml") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u) << "no malformed campaigns in " << kMalformed;
  fs::path d = scratch.fresh_dir("malformed");
  fs::path store = d / "existing.h5";
  make_store(store, "existing");
  const std::string before = slurp(store);
  const auto listing = tree(d);
  for (const auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    Expect want = expectation(f);
    for (bool with_store : {true, false}) {
      std::vector<std::string> args = {"run", f.string()};
      if (with_store) args.insert(args.end(), {"--store", store.string()});
      auto r = run_talus(args, d.string());
      EXPECT_EQ(r.rc, 2) << r.err;
      EXPECT_NE(r.err.find(f.string()), std::string::npos) << "the message does not name the file: " << r.err;
      if (want.line > 0) {
        EXPECT_NE(r.err.find(f.string() + ":" + std::to_string(want.line) + ":"), std::string::npos)
            << "the message does not name line " << want.line << ": " << r.err;
      }
      if (!want.substring.empty()) {
        EXPECT_NE(r.err.find(want.substring), std::string::npos) << r.err;
      }
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
    EXPECT_EQ(slurp(store), before) << "the store changed";
    EXPECT_EQ(tree(d), listing) << "files were created or removed";
  }
}

TEST(Cli, MissingCampaignFileAndBadOptionsExit2) {
  fs::path d = scratch.fresh_dir("missing");
  auto r = run_talus({"run", (d / "nope.yaml").string()}, d.string());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(run_talus({"run"}, d.string()).rc, 2);
  EXPECT_EQ(run_talus({"frobnicate"}, d.string()).rc, 2);
  EXPECT_EQ(run_talus({"summary", (d / "x.h5").string(), "--format", "xml"}, d.string()).rc, 2);
  EXPECT_EQ(run_talus({"run", "c.yaml", "--jobs", "0"}, d.string()).rc, 2);
  EXPECT_EQ(run_talus({"--help"}, d.string()).rc, 0);
  EXPECT_TRUE(tree(d).empty());
}

TEST(Cli, StoreOfAnotherCampaignIsRefused) {
  fs::path d = scratch.fresh_dir("other");
  fs::path store = d / "s.h5";
  make_store(store, "someone-else");
  std::ofstream(d / "c.yaml") << kGoodCampaign;
  const std::string before = slurp(store);
  const auto listing = tree(d);
  auto r = run_talus({"run", "c.yaml", "--store", store.string()}, d.string());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("belongs to campaign 'someone-else'"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(store), before);
  EXPECT_EQ(tree(d), listing);
}

TEST(Cli, SecondRunnerIsRefused) {
  fs::path d = scratch.fresh_dir("locked");
  fs::path store = d / "cli-test.h5";
  make_store(store, "cli-test");
  std::ofstream(d / "c.yaml") << kGoodCampaign;
  const std::string before = slurp(store);
  StoreLock held(StorePaths::of(store.string()).lock, store.string());  // this process is "the first runner"
  auto r = run_talus({"run", "c.yaml", "--store", store.string()}, d.string());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("in use by another `talus run`"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pid " + std::to_string(::getpid())), std::string::npos) << r.err;
  EXPECT_EQ(slurp(store), before);
  EXPECT_FALSE(fs::exists(d / "cli-test.log"));
}

TEST(Cli, DeletingTheLockFileDoesNotLetASecondRunnerIn) {
  // A real runner A on a campaign long enough to be caught running; its lock file is deleted; runner B
  // must be refused (the store's folder is locked too), and A goes on undisturbed until stopped.
  fs::path d = scratch.fresh_dir("lock_deleted");
  std::ofstream(d / "c.yaml") << "name: lock-test\ndefaults: {particles: 60, dt_factor: 0.03, quiet_tff: 50, "
                                 "max_tff: 500}\nruns: [{}]\n";
  const StorePaths paths = StorePaths::of((d / "s.h5").string());
  const std::string out = (d / "a.out").string(), err = (d / "a.err").string();
  pid_t a = talus_test::spawn_talus({"run", "c.yaml", "--store", "s.h5", "--jobs", "1"}, d.string(), out, err);
  bool held = false;
  for (int i = 0; i < 600 && !held; ++i) {  // up to 60 s on a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    held = fs::exists(paths.store) && lock_is_held(paths.lock);
  }
  ASSERT_TRUE(held) << talus_test::slurp(err);
  ASSERT_TRUE(fs::remove(paths.lock));
  auto b = run_talus({"run", "c.yaml", "--store", "s.h5", "--jobs", "1"}, d.string());
  EXPECT_EQ(b.rc, 2) << b.out << b.err;
  EXPECT_NE(b.err.find("in use by another `talus run`"), std::string::npos) << b.err;
  auto st = run_talus({"status", "s.h5"}, d.string());
  EXPECT_NE(st.out.find("runner: a talus run that holds the store's folder"), std::string::npos) << st.out;
  ::kill(a, SIGINT);
  auto ra = talus_test::wait_talus(a, out, err);
  EXPECT_EQ(ra.rc, 130) << ra.out << ra.err;  // A stopped as asked, not by B
  EXPECT_EQ(ra.err.find("cannot"), std::string::npos) << ra.err;
  EXPECT_NO_THROW(read_store_summary(paths.store));
}

TEST(Cli, SimulateRejectsBadSettings) {
  fs::path d = scratch.fresh_dir("simulate");
  struct Case {
    std::string set, must_say;
  };
  for (const Case& c : std::vector<Case>{
           {"patricles=100", "unknown parameter 'patricles'; did you mean 'particles'?"},
           {"particles=0", "valid values of particles: an integer in [1, "},
           {"particles=2.5", "must be an integer"},
           {"friction=-1", "valid values of friction: [0, "},
           {"bo=lots", "bo must be a finite number in [0, "},
           {"dt_factor=", "dt_factor must be a finite number"},
           {"kn", "expected key=value"},
       }) {
    SCOPED_TRACE(c.set);
    auto r = run_talus({"simulate", "--set", c.set, "--out", (d / "r.h5").string()}, d.string());
    EXPECT_EQ(r.rc, 2) << r.err;
    EXPECT_NE(r.err.find(c.must_say), std::string::npos) << r.err;
  }
  EXPECT_TRUE(tree(d).empty());
  auto list = run_talus({"simulate", "--list"});
  EXPECT_EQ(list.rc, 0);
  for (const auto& p : param_table()) EXPECT_NE(list.out.find(p.name), std::string::npos) << p.name;
  for (const auto& p : analysis_param_table()) EXPECT_NE(list.out.find(p.name), std::string::npos) << p.name;
}

TEST(Cli, SummaryCsvHeaderAndStatus) {
  fs::path d = scratch.fresh_dir("summary");
  fs::path store = d / "s.h5";
  make_store(store, "summary-test");
  auto r = run_talus({"summary", store.string(), "--format", "csv"});
  ASSERT_EQ(r.rc, 0) << r.err;
  std::string header = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(header,
            "run_id,status,bo,a_target,a,particles,seed,L0,H0,L_inf,H_inf,eta,phi,eps_inf,steps,wall_s,outcome,"
            "ended_by,settle_id,tau_ff,t_end,fragments,largest_fragment,bonds_made,bonds_broken,lost,threads,engine_revision,"
            "energy_closure,failure");
  EXPECT_NE(r.out.find(",done,"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("not enough runs"), std::string::npos) << r.err;  // the fits, on stderr for csv

  auto t = run_talus({"summary", store.string()});
  EXPECT_EQ(t.rc, 0);
  EXPECT_NE(t.out.find("fits:"), std::string::npos);
  auto m = run_talus({"summary", store.string(), "--format", "markdown"});
  EXPECT_EQ(m.rc, 0);
  EXPECT_NE(m.out.find("| run_id"), std::string::npos) << m.out;

  auto s = run_talus({"status", store.string()});
  EXPECT_EQ(s.rc, 0) << s.err;
  EXPECT_NE(s.out.find("1 runs: 1 done, 0 stable, 0 failed, 0 running, 0 pending"), std::string::npos) << s.out;

  EXPECT_EQ(run_talus({"summary", (d / "none.h5").string()}).rc, 2);
  EXPECT_EQ(run_talus({"status", (d / "none.h5").string()}).rc, 2);
}

TEST(Cli, StatusShowsRunningWhileARunnerHoldsTheStore) {
  fs::path d = scratch.fresh_dir("running");
  fs::path store = d / "s.h5";
  StorePaths paths = StorePaths::of(store.string());
  paths.create_dirs();
  CampaignSpec c = parse_campaign("name: running-test\ndefaults: {particles: 50}\ngrid: {bo: [0, 1, 2]}\n", "t");
  std::ofstream(paths.campaign) << "name: running-test\ndefaults: {particles: 50}\ngrid: {bo: [0, 1, 2]}\n";
  regenerate_store(paths, c, compute_fits);
  std::ofstream(paths.checkpoint(c.runs[1].id)) << "checkpoint";
  auto idle = run_talus({"status", store.string()});
  EXPECT_NE(idle.out.find("0 running, 3 pending"), std::string::npos) << idle.out;
  EXPECT_NE(idle.out.find("[checkpoint: resumes]"), std::string::npos) << idle.out;
  StoreLock held(paths.lock, paths.store);
  auto busy = run_talus({"status", store.string()});
  EXPECT_NE(busy.out.find("1 running, 2 pending"), std::string::npos) << busy.out;
  EXPECT_NE(busy.out.find("runner: pid " + std::to_string(::getpid())), std::string::npos) << busy.out;
  auto csv = run_talus({"summary", store.string(), "--format", "csv"});
  EXPECT_NE(csv.out.find(c.runs[1].id + ",running,"), std::string::npos) << csv.out;
}

TEST(Cli, CollateAddsRunFilesWrittenElsewhere) {
  fs::path d = scratch.fresh_dir("collate");
  fs::path store = d / "s.h5";
  make_store(store, "collate-test");
  StorePaths paths = StorePaths::of(store.string());
  std::ofstream(paths.campaign) << "name: collate-test\ndefaults: {particles: 123}\nruns: [{}, {bo: 7}]\n";
  CampaignSpec c = parse_campaign(talus_test::slurp(paths.campaign), "t");
  ASSERT_EQ(c.runs.size(), 2u);
  // a run file produced by another process (say a batch array task), dropped in place
  RunRecord r;
  r.run_id = c.runs[1].id;
  r.settle_id = settle_id(c.runs[1]);
  r.engine = c.runs[1].engine;
  r.status = RunStatus::stable;
  r.result.outcome = "stable";
  write_run_file(paths.run_file(r.run_id), r);
  auto out = run_talus({"collate", store.string()});
  EXPECT_EQ(out.rc, 0) << out.err;
  StoreSummary s = read_store_summary(store.string());
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.rows[0].status, RunStatus::done);
  EXPECT_EQ(s.rows[1].status, RunStatus::stable);
  EXPECT_EQ(s.rows[1].bo, 7);
}

TEST(Cli, SimulateWritesOneRunFile) {
  fs::path d = scratch.fresh_dir("simulate-run");
  fs::path out = d / "sub" / "one.h5";
  fs::create_directories(d / "sub");  // (a missing folder is refused: test_simulate.cpp)
  auto r = run_talus({"simulate", "--set", "particles=40", "--set", "dt_factor=0.03", "--set", "max_tff=20",
                      "--set", "bo=2", "--threads", "1", "--out", out.string()},
                     d.string());
  ASSERT_TRUE(r.rc == 0 || r.rc == 1) << r.out << r.err;
  RunRecord rec = read_run_file(out.string());
  EXPECT_EQ(rec.engine.particles, 40);
  EXPECT_EQ(rec.engine.bo, 2);
  EXPECT_EQ(rec.engine.dt_factor, 0.03);
  EXPECT_EQ(r.rc == 0, rec.status != RunStatus::failed);
  EXPECT_GT(rec.result.H0, 0);
  EXPECT_EQ(rec.result.deposit.x.size(), 40u);
  EXPECT_FALSE(fs::exists(d / "run.h5"));
}

// `talus bench --trace`: each thread's work and wait in each timed step, numbered as the balancer
// counts its windows (bench/wait_windows.py reads it); a path in no directory is refused before the run.
TEST(Cli, BenchTraceLogsEveryStepOfEveryThread) {
  const fs::path d = scratch.fresh_dir("bench_trace");
  const fs::path trace = d / "trace.csv";
  auto r = run_talus({"bench", "--particles", "200", "--steps", "150", "--threads", "2", "--cache", "", "--trace",
                      trace.string()},
                     d.string());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::istringstream in(slurp(trace));
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find("2 thread(s), 150 steps; window"), std::string::npos) << line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,thread,work_us,wait_us");
  std::map<int, std::set<long>> steps;  // thread -> its steps
  std::map<int, double> waited;         // thread -> its waits [µs]
  while (std::getline(in, line)) {
    long step = -1;
    int thread = -1;
    double work = -1, wait = -1;
    ASSERT_EQ(std::sscanf(line.c_str(), "%ld,%d,%lf,%lf", &step, &thread, &work, &wait), 4) << line;
    EXPECT_GT(work, 0.0) << line;
    EXPECT_GE(wait, 0.0) << line;
    steps[thread].insert(step);
    waited[thread] += wait;
  }
  ASSERT_EQ(steps.size(), 2u);
  for (const auto& [t, s] : steps) {
    EXPECT_EQ(s.size(), 150u) << t;
    EXPECT_EQ(*s.rbegin() - *s.begin(), 149) << t;  // consecutive step numbers
  }
  EXPECT_EQ(*steps[0].begin(), *steps[1].begin());
  for (const auto& [t, w] : waited) EXPECT_GT(w, 0.0) << "thread " << t << "'s waits are measured";

  const auto before = tree(d);
  for (const auto& [path, why] : std::vector<std::pair<fs::path, std::string>>{
           {d / "no" / "trace.csv", "no directory"}, {d, "is a directory"}}) {
    auto bad = run_talus(
        {"bench", "--particles", "200", "--steps", "10", "--cache", (d / "cache").string(), "--trace", path.string()},
        d.string());
    EXPECT_EQ(bad.rc, 2) << path;
    EXPECT_NE(bad.err.find(why), std::string::npos) << bad.err;
  }
  EXPECT_EQ(tree(d), before) << "a refused trace path writes nothing (not even the bench's cache)";
}

// status, summary, collate and profile given the campaign file that was run read that campaign's store
// (the first thing users type); a campaign file that does not load is refused as talus run refuses it.
TEST(Cli, StatusAndSummaryOfACampaignFileReadItsStore) {
  fs::path d = scratch.fresh_dir("campaign-arg");
  std::ofstream(d / "c.yaml") << kGoodCampaign << "store: s.h5\n";
  ASSERT_EQ(run_talus({"run", "c.yaml"}, d.string()).rc, 0);
  const auto by_store = run_talus({"summary", "s.h5", "--format", "csv"}, d.string());
  const auto by_campaign = run_talus({"summary", "c.yaml", "--format", "csv"}, d.string());
  EXPECT_EQ(by_campaign.rc, 0) << by_campaign.err;
  EXPECT_EQ(by_campaign.out, by_store.out);
  EXPECT_NE(by_campaign.err.find("c.yaml is a campaign file; reading its store s.h5"), std::string::npos)
      << by_campaign.err;
  const auto st = run_talus({"status", "c.yaml"}, d.string());
  EXPECT_EQ(st.rc, 0) << st.err;
  EXPECT_NE(st.out.find("campaign 'cli-test'"), std::string::npos) << st.out;
  std::ofstream(d / "bad.yaml") << "name: bad\ngrid:\n  bo: [0, x]\n";
  const auto bad = run_talus({"status", "bad.yaml"}, d.string());
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("bad.yaml:3"), std::string::npos) << bad.err;
}
