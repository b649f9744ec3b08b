// The job queue's order: resumable runs first, then one run of each settled column before a second
// run of any (so that J workers rarely wait on one settling); and the default number of jobs.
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

TEST(Queue, DefaultJobsFillTheCores) {
  int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(default_jobs(1), cores);
  EXPECT_EQ(default_jobs(cores), 1);
  EXPECT_EQ(default_jobs(4 * cores), 1);  // never 0
}
