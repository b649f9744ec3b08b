// The job queue's order: resumable runs first, then the campaign's order with the runs of one settled
// column spread J places apart (so that J workers rarely wait on one settling); and the default number of jobs.
#include <thread>

#include <gtest/gtest.h>

#include "study/queue.hpp"

using namespace talus;

namespace {
RunSpec spec(double a, double bo) {
  RunSpec r;
  r.engine.particles = 100;
  r.engine.a = a;
  r.engine.bo = bo;
  assign_id(r);
  return r;
}
}  // namespace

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
