// The step's instrumentation (engine/step_profile.hpp): a profile attached to the stepper times every
// phase and logs each thread's work and wait a step, and changes no bit; detached, it records nothing.
// The per-step statistics that `talus bench` prints are checked on hand-made logs.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "engine/simulation.hpp"
#include "engine/step_profile.hpp"
#include "scene.hpp"

using namespace talus;
using talus::test::expect_same_state;

namespace {

// A released column with a few pair blocks for each of two threads, and bonds that break.
Simulation released() {
  static const Simulation settled = [] {
    Params p;
    p.particles = 600;
    p.a = 1.5;
    p.bo = 1;
    p.dt_factor = 0.03;
    Simulation s(p, 1);
    s.build_column();
    if (s.settle({}) != Outcome::AtRest) throw std::runtime_error("settle failed: " + s.failure());
    return s;
  }();
  Simulation s = settled;
  s.release();
  s.set_threads(2);
  return s;
}

StepProfile log_of(const std::vector<std::vector<float>>& work) {
  StepProfile p(/*keep_log=*/true);
  p.step_work = work;
  for (const auto& w : work) p.step_wait.emplace_back(w.size(), 0.0f);
  return p;
}

}  // namespace

TEST(StepProfile, AttachedItTimesEveryPhaseAndChangesNoBit) {
  constexpr uint64_t kSteps = 30 * LoadBalance::kWindow + 17;  // new splits, and rebuilds (grains fall skin / 2)
  Simulation plain = released(), timed = released();
  StepProfile profile(/*keep_log=*/true);
  timed.stepper().set_profile(&profile);
  const std::size_t rebuilds = timed.pairs().rebuilds();
  plain.step(kSteps);
  timed.step(kSteps);
  expect_same_state(plain, timed);
  ASSERT_GT(timed.pairs().rebuilds(), rebuilds) << "the steps should rebuild the list";
  EXPECT_GT(profile.neighbour, 0.0);
  EXPECT_GT(profile.force, 0.0);
  EXPECT_GT(profile.integrate, 0.0);
  ASSERT_EQ(profile.thread.size(), 2u);
  ASSERT_EQ(profile.logged_steps(), kSteps);
  for (int t = 0; t < 2; ++t) {
    const PhaseTimes& ph = profile.thread[t];
    EXPECT_GT(ph.kick, 0.0) << "thread " << t;
    EXPECT_GT(ph.pairs, 0.0) << "thread " << t;
    EXPECT_GT(ph.gather, 0.0) << "thread " << t;
    EXPECT_GT(ph.rebuild, 0.0) << "thread " << t;
    EXPECT_GT(ph.split, 0.0) << "thread " << t;
    ASSERT_EQ(profile.step_work[t].size(), kSteps);
    ASSERT_EQ(profile.step_wait[t].size(), kSteps);
    // the logged work of the steps is the pairs and gathers (the first step's log leaves out the run's kick)
    double logged = 0;
    for (float w : profile.step_work[t]) logged += w;
    EXPECT_NEAR(logged * 1e-6, ph.pairs + ph.gather, 1e-3 * (ph.pairs + ph.gather) + 1e-5) << "thread " << t;
  }
  // detached, the profile is left as it was
  const StepProfile before = profile;
  timed.stepper().set_profile(nullptr);
  timed.step(50);
  plain.step(50);
  expect_same_state(plain, timed);
  EXPECT_EQ(profile.force, before.force);
  EXPECT_EQ(profile.neighbour, before.neighbour);
  EXPECT_EQ(profile.thread[0].pairs, before.thread[0].pairs);
  EXPECT_EQ(profile.logged_steps(), kSteps);
}

TEST(StepProfile, WithoutALogItStillTimesThePhases) {
  Simulation s = released();
  StepProfile profile;  // keep_log false
  s.stepper().set_profile(&profile);
  s.step(20);
  ASSERT_EQ(profile.thread.size(), 2u);
  EXPECT_GT(profile.thread[0].pairs, 0.0);
  EXPECT_TRUE(profile.step_work.empty());
  EXPECT_EQ(profile.logged_steps(), 0u);
}

TEST(StepProfile, WorkStatisticsOfAHandMadeLog) {
  // thread 1's work runs against thread 0's; their difference grows by the same step each step
  const StepWorkStats s = step_work_stats(log_of({{1, 2, 3, 4}, {4, 3, 2, 1}}));
  EXPECT_EQ(s.median_us, (std::vector<double>{3, 3}));  // the upper median of an even count
  EXPECT_EQ(s.p90_us, (std::vector<double>{4, 4}));
  // slowest over the mean: 4 - 2.5, 3 - 2.5, 3 - 2.5, 4 - 2.5
  EXPECT_DOUBLE_EQ(s.barrier_excess_us, 1.0);
  EXPECT_DOUBLE_EQ(s.work_correlation, -1.0);
  EXPECT_DOUBLE_EQ(s.difference_lag1, 1.0);  // differences -3, -1, 1, 3: each the last plus 2

  // the steps every thread logged: the shorter log bounds them
  const StepProfile uneven = log_of({{5, 1, 9, 7, 3}, {2, 2, 2}});
  EXPECT_EQ(uneven.logged_steps(), 3u);
  const StepWorkStats u = step_work_stats(uneven);
  EXPECT_EQ(u.median_us, (std::vector<double>{5, 2}));  // of 5, 1, 9 and of 2, 2, 2
  EXPECT_DOUBLE_EQ(u.work_correlation, 0.0);             // a constant log has no correlation
  EXPECT_DOUBLE_EQ(u.barrier_excess_us, (1.5 + 0.5 + 3.5) / 3);

  // one thread: its median and percentile only
  const StepWorkStats one = step_work_stats(log_of({{2, 8, 4, 6, 10, 1, 3, 5, 7, 9}}));
  EXPECT_EQ(one.median_us, (std::vector<double>{6}));
  EXPECT_EQ(one.p90_us, (std::vector<double>{10}));
  EXPECT_EQ(one.barrier_excess_us, 0.0);
}
