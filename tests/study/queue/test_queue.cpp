// The job queue's order: resumable runs first, then longest expected first (the cost model) without the
// runs of one settled column waiting on its settling, or (order: listed) the campaign's order with the runs
// of one settled column spread J places apart; the default number of jobs; the share of the cores.
#include <algorithm>
#include <thread>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "study/campaign/cost_model.hpp"
#include "study/queue/queue.hpp"
#include "scratch.hpp"

using namespace talus;

namespace {
RunSpec spec(double a, double bo, int64_t particles = 100) {
  RunSpec r;
  r.engine.particles = particles;
  r.engine.a = a;
  r.engine.bo = bo;
  assign_id(r);
  return r;
}
std::vector<std::string> ids(const std::vector<RunSpec>& runs) {
  std::vector<std::string> out;
  for (const auto& r : runs) out.push_back(r.id);
  return out;
}
}  // namespace

TEST(Queue, LongestExpectedRunsGoFirst) {
  // listed short first: three columns of 200, 800 and 400 grains
  const std::vector<RunSpec> runs = {spec(1, 0, 200), spec(1, 0, 800), spec(1, 0, 400)};
  const CostModel prior;
  ASSERT_GT(prior.expected(runs[1].engine).total(), prior.expected(runs[2].engine).total());
  auto order = schedule_longest_first(runs, nullptr, 1, prior, nullptr);
  EXPECT_EQ(ids(order), (std::vector<std::string>{runs[1].id, runs[2].id, runs[0].id}));
  // the campaign's order (order: listed) keeps them as listed
  EXPECT_EQ(ids(schedule(runs, nullptr, 1)), ids(runs));
  // a run with a checkpoint still goes first, whatever its cost
  order = schedule_longest_first(runs, [&](const RunSpec& r) { return r.id == runs[0].id; }, 1, prior, nullptr);
  EXPECT_EQ(ids(order), (std::vector<std::string>{runs[0].id, runs[1].id, runs[2].id}));
}

TEST(Queue, TheStoresFinishedRunsDecideTheOrder) {
  // One column, Bo 0 listed before Bo 30. The prior expects the Bo = 30 column to stand (its bonds hold
  // its weight: study/campaign/cost_model.hpp) and so to last longest; finished runs of the store in which Bo = 30
  // collapsed in half the granular run's time put Bo 0 first again.
  const std::vector<RunSpec> runs = {spec(2, 0, 500), spec(2, 30, 500)};
  ASSERT_EQ(settle_id(runs[0]), settle_id(runs[1]));
  ASSERT_GT(stand_chance(runs[1].engine), 0.9);
  EXPECT_EQ(ids(schedule_longest_first(runs, nullptr, 2, CostModel(), nullptr)),
            (std::vector<std::string>{runs[1].id, runs[0].id}));
  const CostModel prior;
  const double steps = prior.expected(runs[0].engine).collapse / 500.0;
  std::vector<CostSample> finished;
  for (double bo : {0.0, 30.0}) {
    CostSample s{spec(2, bo, 500).engine, 0, 0};
    s.collapse_steps = static_cast<uint64_t>(steps * (bo > 0 ? 0.5 : 1.0));
    finished.push_back(s);
  }
  const CostModel learnt(finished);
  ASSERT_LT(learnt.expected(runs[1].engine).collapse, learnt.expected(runs[0].engine).collapse);
  EXPECT_EQ(ids(schedule_longest_first(runs, nullptr, 2, learnt, nullptr)), ids(runs));
}

TEST(Queue, LongestFirstKeepsAColumnsRunsFromWaitingOnItsSettling) {
  // A tall column (a = 8, the dearest) with three Bo and a squat one (a = 1) with three Bo, on two workers.
  // The Bo are too weak to hold either column up (a squat column that may stand would be the dearest).
  std::vector<RunSpec> runs;
  for (double a : {1.0, 8.0})
    for (double bo : {0.0, 1.0, 2.0}) runs.push_back(spec(a, bo, 400));
  const CostModel prior;
  const std::string tall = settle_id(runs[3]), squat = settle_id(runs[0]);
  auto order = schedule_longest_first(runs, nullptr, 2, prior, nullptr);
  ASSERT_EQ(order.size(), 6u);
  EXPECT_EQ(settle_id(order[0]), tall) << "the longest first";
  EXPECT_EQ(settle_id(order[1]), squat) << "the second worker does not wait on the tall column's settling";
  // on one worker nothing waits: the tall column's runs, then the squat one's
  order = schedule_longest_first(runs, nullptr, 1, prior, nullptr);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(settle_id(order[i]), tall) << i;
  // a cached tall column: its runs can all start at once, on both workers
  order = schedule_longest_first(runs, nullptr, 2, prior, [&](const std::string& c) { return c == tall; });
  EXPECT_EQ(settle_id(order[0]), tall);
  EXPECT_EQ(settle_id(order[1]), tall);
  // every run is there once
  auto got = ids(order), want = ids(runs);
  std::sort(got.begin(), got.end()), std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
}

TEST(Queue, FinishedWorkersCoresGoToTheRunningRuns) {
  CoreShare share(2, 1);  // jobs 2 x threads 1
  share.started(0, 2000);
  share.started(1, 2000);
  EXPECT_EQ(share.threads_of(0), 1);
  share.ended(1);
  EXPECT_EQ(share.threads_of(0), 1) << "runs are left to start: they need the core";
  share.started(1, 100);
  share.drained();
  EXPECT_EQ(share.threads_of(0), 1) << "both cores busy";
  share.ended(1);
  EXPECT_EQ(share.threads_of(0), 2) << "no run left to start: the finished worker's core";
  // a small run does not take a thread it would be slower with (under kGrainsPerThread grains a thread)
  CoreShare small(4, 1);
  small.started(0, 100);
  small.started(1, 2 * CoreShare::kGrainsPerThread);
  small.drained();
  EXPECT_EQ(small.threads_of(0), 1);
  EXPECT_EQ(small.threads_of(1), 2);
  // threads x jobs: two runs of two threads, one ends: the other takes four
  CoreShare wide(2, 2);
  wide.started(0, 10000), wide.started(1, 10000);
  wide.drained();
  EXPECT_EQ(wide.threads_of(0), 2);
  wide.ended(1);
  EXPECT_EQ(wide.threads_of(0), 4);
}

TEST(Queue, ScheduleSpreadsSettledColumnsAndResumesFirst) {
  // campaign order: a = 1 with three Bo, then a = 2 with three Bo
  std::vector<RunSpec> runs;
  for (double a : {1.0, 2.0})
    for (double bo : {0.0, 10.0, 20.0}) runs.push_back(spec(a, bo));
  ASSERT_EQ(settle_id(runs[0]), settle_id(runs[2]));
  ASSERT_NE(settle_id(runs[0]), settle_id(runs[3]));
  const std::string resumable = runs[4].id;  // (a = 2, Bo = 10) has a checkpoint
  auto order = schedule(runs, [&](const RunSpec& r) { return r.id == resumable; });
  ASSERT_EQ(order.size(), 6u);
  EXPECT_EQ(order[0].id, resumable);
  // then the first run of each column, in campaign order, then the second of each, ...
  EXPECT_EQ(order[1].id, runs[0].id);
  EXPECT_EQ(order[2].id, runs[3].id);
  EXPECT_EQ(order[3].id, runs[1].id);
  EXPECT_EQ(order[4].id, runs[2].id);
  EXPECT_EQ(order[5].id, runs[5].id);
  // without checkpoints: columns interleaved, campaign order within a column
  auto plain = schedule(runs, nullptr);
  std::vector<std::string> want = {runs[0].id, runs[3].id, runs[1].id, runs[4].id, runs[2].id, runs[5].id};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(plain[i].id, want[i]) << i;
}

TEST(Queue, SpreadKeepsTheCampaignOrderAcrossManyColumns) {
  // campaign order: pairs (Bo 0, Bo 30) of one column each, for five columns (a = 1..5): the user listed
  // them by priority. With J = 2 a column's second run comes two places after its first, so the order stays
  // close to the campaign's instead of running every column's Bo = 0 before any Bo = 30.
  std::vector<RunSpec> runs;
  for (double a : {1.0, 2.0, 3.0, 4.0, 5.0})
    for (double bo : {0.0, 30.0}) runs.push_back(spec(a, bo));
  // slots: column c's Bo 0 at c, its Bo 30 at c + 2; ties keep the campaign's order.
  std::vector<std::size_t> want = {0, 2, 1, 4, 3, 6, 5, 8, 7, 9};
  auto two = schedule(runs, nullptr, 2);
  ASSERT_EQ(two.size(), runs.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(two[i].id, runs[want[i]].id) << i;
  // one worker: the campaign's order exactly
  auto one = schedule(runs, nullptr, 1);
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(one[i].id, runs[i].id) << i;
  // a run listed last stays last even if its column was settled first (it is not pulled forward)
  std::vector<RunSpec> late = runs;
  late.push_back(spec(1.0, 60.0));
  ASSERT_EQ(settle_id(late.back()), settle_id(late.front()));
  // with J = 2 it comes before the last Bo = 30 run (slot 10 by right, that one is delayed to 10 + 1/2)
  EXPECT_EQ(schedule(late, nullptr, 2)[9].id, late.back().id);
  EXPECT_EQ(schedule(late, nullptr, 1).back().id, late.back().id);
  // the default: every column's first run before any second run
  auto all = schedule(runs, nullptr);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(all[i].id, runs[2 * i].id) << i;
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(all[5 + i].id, runs[2 * i + 1].id) << i;
}

TEST(Queue, DefaultJobsFillTheCores) {
  int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(default_jobs(1), cores);
  EXPECT_EQ(default_jobs(cores), 1);
  EXPECT_EQ(default_jobs(4 * cores), 1);  // never 0
}

TEST(Queue, ARunKeepsOfferedThreadsOnlyIfTheyPay) {
  ThreadTrial t(1);
  // 1000 steps/s on one thread, measured over two ticks and 0.5 s; no offer is taken before
  EXPECT_EQ(t.at_tick(0.0, 0, 3, 2), 1);
  EXPECT_EQ(t.at_tick(0.3, 300, 3, 2), 1) << "not measured yet";
  EXPECT_EQ(t.at_tick(0.6, 600, 3, 2), 2) << "measured: the offer is tried";
  EXPECT_NE(t.why().find("now on 2 thread(s)"), std::string::npos);
  // two threads at 1050 steps/s: not kGain faster, back to one, and no new try for kRetryS
  EXPECT_EQ(t.at_tick(0.9, 600 + 315, 3, 2), 2);
  EXPECT_EQ(t.at_tick(1.2, 600 + 630, 3, 2), 1);
  EXPECT_NE(t.why().find("back on 1 thread(s)"), std::string::npos) << t.why();
  EXPECT_EQ(t.at_tick(2.0, 2000, 3, 2), 1);
  EXPECT_EQ(t.at_tick(3.0, 3000, 3, 2), 1);
  // after kRetryS it tries again, and two threads at 1800 steps/s stay
  const double r = 1.2 + ThreadTrial::kRetryS;
  const uint64_t s = 70000;
  EXPECT_EQ(t.at_tick(r, s, 3, 2), 2);
  EXPECT_EQ(t.at_tick(r + 0.3, s + 540, 3, 2), 2);
  EXPECT_EQ(t.at_tick(r + 0.6, s + 1080, 3, 2), 2);
  EXPECT_EQ(t.why(), "") << "kept";
  EXPECT_EQ(t.at_tick(r + 5.0, s + 9000, 3, 2), 2);
  // a new phase measures afresh before any trial
  ThreadTrial u(1);
  u.at_tick(0.0, 0, 1, 1);
  u.at_tick(0.3, 300, 1, 1);
  u.at_tick(0.6, 600, 1, 1);
  EXPECT_EQ(u.at_tick(0.7, 0, 3, 2), 1) << "the collapse starts: not measured yet";
}
