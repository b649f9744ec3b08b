// Resume (docs/campaigns.md, "Stopping and resuming"): a tiny campaign (60 particles, two Bo sharing
// one settled column) is run uninterrupted; then, in fresh stores, the real `talus` process is SIGKILLed at several points
// (while settling, mid-collapse, right after a checkpoint, while writing a result, after it, while
// regenerating the store), at a random instant, and stopped with SIGINT, and resumed each time by
// the same command. Every physical number of the final store (summary, scalars, time series,
// deposit, grain-size curve) must equal the uninterrupted run's bit for bit.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "scratch.hpp"
#include "same_bits.hpp"
#include "talus_exec.hpp"
#include "tiny_campaign.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::Exec;
using talus_test::run_args;
using talus_test::run_talus;
using talus_test::same_bits;

namespace {

const talus_test::Scratch scratch("resume");

const std::string kCampaign = talus_test::tiny_campaign_head("resume-test", 60) + "grid:\n  bo: [0, 5]\n";

using Store = talus_test::CampaignDir;

Store fresh(const std::string& name) {
  return talus_test::campaign_dir(scratch.fresh_dir(name), kCampaign, "resume-test.h5");
}

// Every physical number of the two stores; wall_s and threads are not physics.
void expect_same_physics(const Store& ref, const Store& got) {
  StoreSummary a = read_store_summary(ref.store.string()), b = read_store_summary(got.store.string());
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_EQ(a.rows.size(), 2u);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    SummaryRow x = a.rows[i], y = b.rows[i];
    EXPECT_NE(x.status, RunStatus::pending);
    x.wall_s = y.wall_s = 0;
    std::string cx = format_rows({x}, TableFormat::Csv), cy = format_rows({y}, TableFormat::Csv);
    EXPECT_EQ(cx, cy);
    RunRecord p = read_run_file(StorePaths::of(ref.store.string()).run_file(x.run_id));
    RunRecord q = read_run_file(StorePaths::of(got.store.string()).run_file(y.run_id));
    const RunResult &u = p.result, &v = q.result;
    EXPECT_EQ(u.outcome, v.outcome);
    EXPECT_EQ(u.ended_by, v.ended_by);
    if (x.status == RunStatus::done || x.status == RunStatus::stable) {
      EXPECT_TRUE(u.ended_by == "rest" || u.ended_by == "settled" || u.ended_by == "standing") << u.ended_by;
    }
    for (auto m : {&RunResult::L0, &RunResult::H0, &RunResult::a, &RunResult::tau_ff, &RunResult::L_inf,
                   &RunResult::H_inf, &RunResult::eta, &RunResult::phi, &RunResult::eps_inf, &RunResult::t_end,
                   &RunResult::energy_initial, &RunResult::energy_closure})
      EXPECT_TRUE(same_bits(u.*m, v.*m)) << x.run_id;
    EXPECT_EQ(u.steps, v.steps);
    EXPECT_EQ(u.settle_steps, v.settle_steps);
    EXPECT_EQ(u.bonds_broken, v.bonds_broken);
    EXPECT_GT(u.series.t.size(), 3u);
    EXPECT_TRUE(same_bits(u.series.t, v.series.t));
    EXPECT_TRUE(same_bits(u.series.front, v.series.front));
    EXPECT_TRUE(same_bits(u.series.eps, v.series.eps));
    EXPECT_TRUE(same_bits(u.series.kinetic, v.series.kinetic));
    EXPECT_TRUE(same_bits(u.series.potential, v.series.potential));
    EXPECT_TRUE(same_bits(u.series.elastic, v.series.elastic));
    EXPECT_TRUE(same_bits(u.series.dissipated, v.series.dissipated));
    EXPECT_TRUE(same_bits(u.series.broken, v.series.broken));
    EXPECT_TRUE(same_bits(u.series.bonds_intact, v.series.bonds_intact));
    EXPECT_TRUE(same_bits(u.series.fragments, v.series.fragments));
    EXPECT_EQ(u.deposit.x.size(), 60u);
    EXPECT_TRUE(same_bits(u.deposit.x, v.deposit.x));
    EXPECT_TRUE(same_bits(u.deposit.z, v.deposit.z));
    EXPECT_TRUE(same_bits(u.deposit.z0, v.deposit.z0));
    EXPECT_TRUE(same_bits(u.deposit.fragment, v.deposit.fragment));
    EXPECT_TRUE(same_bits(u.grain.s, v.grain.s));
    EXPECT_TRUE(same_bits(u.grain.F, v.grain.F));
  }
}

// Runs the campaign until it finishes, at most `tries` times.
Exec finish(const Store& s, int tries = 3) {
  Exec r;
  for (int i = 0; i < tries; ++i) {
    r = run_talus(run_args(s, "1", "0"), s.dir.string());
    if (r.rc == 0) break;
  }
  return r;
}

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ref_ = new Store(fresh("reference"));
    // Two jobs at once on one settled column: it is settled once (the other job waits, then loads it).
    auto t0 = std::chrono::steady_clock::now();
    ref_run_ = new Exec(run_talus(run_args(*ref_, "2", "1000"), ref_->dir.string()));
    ref_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() {
    delete ref_;
    delete ref_run_;
  }
  static Store* ref_;
  static Exec* ref_run_;
  static double ref_seconds_;  // wall time of the uninterrupted campaign
};
Store* Resume::ref_ = nullptr;
Exec* Resume::ref_run_ = nullptr;
double Resume::ref_seconds_ = 1.0;

}  // namespace

TEST_F(Resume, UninterruptedReferenceSettlesOnce) {
  ASSERT_EQ(ref_run_->rc, 0) << ref_run_->out << ref_run_->err;
  std::string log = talus_test::slurp((ref_->dir / "resume-test.log").string());
  std::size_t settles = 0;
  for (std::size_t p = 0; (p = log.find("settling column", p)) != std::string::npos; ++p) ++settles;
  EXPECT_EQ(settles, 1u) << log;
  StoreSummary s = read_store_summary(ref_->store.string());
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.rows[0].settle_id, s.rows[1].settle_id);
  // a second run of a finished campaign runs nothing and changes no result
  auto again = run_talus(run_args(*ref_, "2", "1000"), ref_->dir.string());
  EXPECT_EQ(again.rc, 0) << again.err;
  EXPECT_NE(again.out.find("2 finished before, 0 to run"), std::string::npos) << again.out;
}

TEST_F(Resume, KilledAtEveryStageResumesBitwise) {
  ASSERT_EQ(ref_run_->rc, 0);
  Store s = fresh("killed");
  // Each runner is SIGKILLed at the named point; the next one resumes from what is on disk.
  const std::vector<std::string> points = {
      "settle_tick:3",       // settling, just after a checkpoint of the settling column
      "settled_written",     // the settled column cached, the run not yet released
      "collapse_tick:4",     // mid-collapse
      "checkpoint_written:3",// right after a checkpoint
      "run_file_tmp",        // while writing a result: complete temporary, not yet in place
      "run_file_committed",  // the result in place, its checkpoint not yet removed
      "store_copy",          // while regenerating the store
  };
  for (const auto& p : points) {
    SCOPED_TRACE(p);
    auto r = run_talus(run_args(s, "1", "0"), s.dir.string(), {"TALUS_TEST_KILL=" + p});
    EXPECT_TRUE(r.signalled && r.rc == 128 + SIGKILL) << "kill point " << p << " not reached: rc " << r.rc << "\n"
                                                      << r.out << r.err;
    // the store, if any, is always a readable store
    if (fs::exists(s.store)) {
      EXPECT_NO_THROW(read_store_summary(s.store.string()));
    }
  }
  auto status = run_talus({"status", s.store.string()});
  EXPECT_EQ(status.rc, 1) << "runs not finished yet (README): " << status.err;
  auto r = finish(s);
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  expect_same_physics(*ref_, s);
  // nothing left over
  StorePaths paths = StorePaths::of(s.store.string());
  EXPECT_TRUE(list_files(paths.checkpoints, ".ckpt").empty());
  EXPECT_TRUE(list_files(paths.runs, ".tmp").empty());
  EXPECT_FALSE(fs::exists(paths.store_tmp));
}

TEST_F(Resume, RandomSigkillAndSigintResumeBitwise) {
  ASSERT_EQ(ref_run_->rc, 0);
  {  // killed long after the last checkpoint (only the first tick of a runner checkpoints when the
     // interval is 1000 minutes): the run resumes from its early checkpoint and redoes the rest
    Store s = fresh("old-checkpoint");
    auto r = run_talus(run_args(s, "1", "1000"), s.dir.string(), {"TALUS_TEST_KILL=collapse_tick:6"});
    EXPECT_TRUE(r.signalled) << r.out << r.err;
    EXPECT_EQ(list_files(StorePaths::of(s.store.string()).checkpoints, ".ckpt").size(), 1u);
    r = finish(s);
    ASSERT_EQ(r.rc, 0) << r.out << r.err;
    expect_same_physics(*ref_, s);
  }
  Store s = fresh("signals");
  auto dir = s.dir.string();
  // SIGKILL from outside at an arbitrary instant (40% into the time the whole campaign takes)
  const auto at = [](double sec) { return std::chrono::milliseconds(std::max<long>(30, std::lround(1000 * sec))); };
  {
    pid_t pid = talus_test::spawn_talus(run_args(s, "2", "0"), dir, dir + "/o1", dir + "/e1");
    std::this_thread::sleep_for(at(0.4 * ref_seconds_));
    ::kill(pid, SIGKILL);
    Exec r = talus_test::wait_talus(pid, dir + "/o1", dir + "/e1");
    EXPECT_TRUE(r.signalled) << "the campaign finished before the kill: " << r.out;
  }
  // SIGINT: checkpoint and exit 130
  {
    pid_t pid = talus_test::spawn_talus(run_args(s, "1", "1000"), dir, dir + "/o2", dir + "/e2");
    std::this_thread::sleep_for(at(0.3 * ref_seconds_));
    ::kill(pid, SIGINT);
    Exec r = talus_test::wait_talus(pid, dir + "/o2", dir + "/e2");
    if (r.rc != 0) {  // (0: the campaign happened to finish first)
      EXPECT_EQ(r.rc, 130) << r.out << r.err;
      EXPECT_NE(r.out.find("stopped"), std::string::npos) << r.out;
    }
  }
  auto r = finish(s);
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  expect_same_physics(*ref_, s);
}

TEST_F(Resume, GrownGridRunsOnlyNewPointsAndFailuresAreRecorded) {
  ASSERT_EQ(ref_run_->rc, 0);
  Store s = fresh("grown");
  fs::copy(ref_->dir, s.dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  // one more Bo, and an explicit run that times out at once (max_tff = 0.01): a failed run
  std::ofstream(s.campaign) << kCampaign << "  # grown\nruns:\n  - {bo: 5, max_tff: 0.01}\n";
  auto r = run_talus(run_args(s, "1", "1000"), s.dir.string());
  EXPECT_EQ(r.rc, 1) << r.out << r.err;  // a run failed
  EXPECT_NE(r.out.find("3 runs: 2 finished before, 1 to run"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED (max_time)"), std::string::npos) << r.out;
  auto st = run_talus({"status", s.store.string()});
  EXPECT_NE(st.out.find("3 runs: "), std::string::npos) << st.out;
  EXPECT_NE(st.out.find(" 1 failed, 0 running, 0 pending"), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("max_time: still changing at max_tff"), std::string::npos) << st.out;
  auto csv = run_talus({"summary", s.store.string(), "--format", "csv"});
  EXPECT_NE(csv.out.find(",failed,5,"), std::string::npos) << csv.out;
  // the two old runs are the reference's, untouched
  StoreSummary a = read_store_summary(ref_->store.string()), b = read_store_summary(s.store.string());
  ASSERT_EQ(b.rows.size(), 3u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a.rows[i].run_id, b.rows[i].run_id);
    EXPECT_TRUE(same_bits(a.rows[i].eta, b.rows[i].eta));
    EXPECT_TRUE(same_bits(a.rows[i].wall_s, b.rows[i].wall_s));  // not rerun
  }
  // a failed run is not rerun ... unless asked
  r = run_talus(run_args(s, "1", "1000"), s.dir.string());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("3 finished before, 0 to run"), std::string::npos) << r.out;
  auto args = run_args(s, "1", "1000");
  args.push_back("--retry-failed");
  r = run_talus(args, s.dir.string());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("2 finished before, 1 to run"), std::string::npos) << r.out;
}
