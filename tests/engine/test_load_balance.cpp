// The threads' shares of the loops follow their measured speeds (engine/load_balance.hpp), and the
// ranges they give always cover each loop exactly once. That the results do not depend on the
// shares is Determinism.SameBitsForOneAndTwoThreads (the shares move during that run).
#include <gtest/gtest.h>

#include "engine/load_balance.hpp"

using namespace talus;

namespace {
// The end of step `s`: an update at every window's end, as the stepping loop makes them (the loops below
// count in windows: 20 windows take the shares to within 1e-6 of their limit).
void end_step(LoadBalance& lb, int s) {
  if ((s + 1) % LoadBalance::kWindow == 0) lb.update();
}
// Step s of synthetic work, split exactly by the shares (as the stepper tells the balancer at each split):
// thread t needs share / speed[t] seconds.
void run_step(LoadBalance& lb, const std::vector<double>& speed, int s) {
  for (int t = 0; t < lb.threads(); ++t) lb.worked(t, lb.share(t)), lb.note(t, lb.share(t) / speed[t]);
  end_step(lb, s);
}
}  // namespace

TEST(LoadBalance, SharesConvergeToTheThreadsSpeeds) {
  LoadBalance lb(2);
  EXPECT_DOUBLE_EQ(lb.share(0), 0.5);
  const std::vector<double> speed{1.0, 0.8};  // the second core 20 % slower
  for (int s = 0; s < 20 * LoadBalance::kWindow; ++s) run_step(lb, speed, s);
  EXPECT_NEAR(lb.share(0), 1.0 / 1.8, 1e-6);
  EXPECT_NEAR(lb.share(1), 0.8 / 1.8, 1e-6);
}

TEST(LoadBalance, TheFirstWindowSetsTheShares) {
  LoadBalance lb(2);
  const std::vector<double> speed{1.0, 0.6};
  for (int s = 0; s < LoadBalance::kWindow; ++s) run_step(lb, speed, s);
  EXPECT_NEAR(lb.share(0), 1.0 / 1.6, 1e-9);  // at once, not halfway from 0.5
}

TEST(LoadBalance, AStallOfTheHostDoesNotMoveTheShares) {
  LoadBalance lb(2);
  const std::vector<double> speed{1.0, 1.0};
  int s = 0;
  for (; s < 10 * LoadBalance::kWindow; ++s) run_step(lb, speed, s);
  ASSERT_NEAR(lb.share(0), 0.5, 1e-12);
  // one step of thread 0 fifty times as long (the host took its vCPU): counted as two steps, the window
  // reads thread 0 one step in a hundred slower and the shares move by under 1e-3 (counted in full, the
  // stall would read as a thread a third slower, and move them by ~0.03)
  lb.worked(0, lb.share(0)), lb.worked(1, lb.share(1));
  lb.note(0, 50 * lb.share(0) / speed[0]), lb.note(1, lb.share(1) / speed[1]);
  end_step(lb, s++);
  for (; s % LoadBalance::kWindow != 0; ++s) run_step(lb, speed, s);
  EXPECT_NEAR(lb.share(0), 0.5, 1e-3);
  EXPECT_LT(lb.share(0), 0.5);  // it still counts, as two steps
}

TEST(LoadBalance, TheSharesFollowAChangeOfSpeedByAtLeastTheFloor) {
  LoadBalance lb(2);
  int s = 0;
  for (; s < 50 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 1.0}, s);
  // thread 1's vCPU now half as fast: each later window moves the shares a quarter of the way (the
  // running mean over 5 000 steps would move them a fiftieth)
  for (; s < 51 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 0.5}, s);
  EXPECT_NEAR(lb.share(0), 0.5 + LoadBalance::kGainFloor * (2.0 / 3.0 - 0.5), 1e-9);
  for (; s < 80 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 0.5}, s);
  EXPECT_NEAR(lb.share(0), 2.0 / 3.0, 1e-3);
}

TEST(LoadBalance, StepsUnderTwiceTheMedianCountInFull) {
  LoadBalance lb(2);
  // thread 0: 30 short steps, 50 median ones and 20 of 1.9 median (rebuilds, the host's slices): 106
  // median steps in all, as thread 1's 100 steps of 1.06; equal busy times leave the shares at one half
  // (a clip at twice the shortest step, not the median, would cut the 1.9s and move them to ~0.53)
  lb.worked(0, 0.5), lb.worked(1, 0.5);
  for (int s = 0; s < LoadBalance::kWindow; ++s) {
    lb.note(0, s < 30 ? 0.6 : s < 80 ? 1.0 : 1.9);
    lb.note(1, 1.06);
    end_step(lb, s);
  }
  EXPECT_NEAR(lb.share(0), 0.5, 1e-12);
}

TEST(LoadBalance, TheFirstWindowAfterAResetSetsTheShares) {
  LoadBalance lb(2);
  int s = 0;
  for (; s < 10 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 1.0}, s);
  lb.reset(2);
  for (; s < 11 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 0.6}, s);
  EXPECT_NEAR(lb.share(0), 1.0 / 1.6, 1e-9);  // the running mean starts again: at once
}

TEST(LoadBalance, AWindowPastItsRoomSumsItsLastNotes) {
  LoadBalance lb(2);
  // 150 notes in one window (a caller breaking "one note a step"): nothing is written past the window;
  // the last 51 are summed into its last step, which the clip counts as two median steps, so both
  // threads read as 101 median steps (thread 0's extra notes twice as long as thread 1's: 200 against
  // 150 in full) and the shares stay
  lb.worked(0, 0.5), lb.worked(1, 0.5);
  for (int s = 0; s < 150; ++s) lb.note(0, s < 100 ? 1.0 : 2.0), lb.note(1, 1.0);
  lb.update();
  EXPECT_NEAR(lb.share(0), 0.5, 1e-12);
  EXPECT_NEAR(lb.share(0) + lb.share(1), 1.0, 1e-12);
}

TEST(LoadBalance, SpeedsAreReadFromTheWorkEachThreadWasGiven) {
  // shares of one half, but the split of whole blocks gave thread 0 six tenths of the work: equal busy
  // times then mean thread 0 is 1.5 times as fast, and the shares go to 0.6 (read from the shares, the
  // speeds would look equal and the shares stay, with thread 1 waiting a fifth of every step)
  LoadBalance lb(2);
  lb.worked(0, 0.6), lb.worked(1, 0.4);
  for (int s = 0; s < LoadBalance::kWindow; ++s) lb.note(0, 1.0), lb.note(1, 1.0), end_step(lb, s);
  EXPECT_NEAR(lb.share(0), 0.6, 1e-12);
  // a thread given nothing has no speed to read (its busy time is a few timer calls): the shares stay
  // (read from its share, it would look ten million times as fast, and the work would swing to it)
  const double before = lb.share(0);
  lb.worked(0, 1.0), lb.worked(1, 0.0);
  for (int s = LoadBalance::kWindow; s < 2 * LoadBalance::kWindow; ++s)
    lb.note(0, 1.0), lb.note(1, 1e-7), end_step(lb, s);
  EXPECT_EQ(lb.share(0), before);
}

TEST(LoadBalance, AWindowSplitAnewIsReadByItsStepsMeanFraction) {
  // equal speeds; a rebuild 90 steps into the window gives thread 0 six tenths of the pairs instead of
  // half, and both threads stay equally busy: read by the steps' mean fraction (0.51), thread 0 is a
  // little faster; read by the last split alone (0.6), it would look 1.5 times as fast
  LoadBalance lb(2);
  for (int s = 0; s < LoadBalance::kWindow; ++s) {
    const double f = s < 90 ? 0.5 : 0.6;
    lb.worked(0, f), lb.worked(1, 1.0 - f);
    lb.note(0, 1.0), lb.note(1, 1.0), end_step(lb, s);
  }
  EXPECT_NEAR(lb.share(0), 0.51, 1e-12);
}

TEST(LoadBalance, PinTakesOneSharePerThread) {
  LoadBalance lb(2);
  EXPECT_THROW(lb.pin({1.0}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(lb.share(0), 0.5);
}

TEST(LoadBalance, OneSlowWindowCannotStarveAThread) {
  LoadBalance lb(2);
  for (int s = 0; s < 20 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 1e-6}, s);
  EXPECT_GE(lb.share(1), 0.25 / 2 - 1e-12);
  EXPECT_NEAR(lb.share(0) + lb.share(1), 1.0, 1e-12);
}

TEST(LoadBalance, RangesCoverEveryLoopOnce) {
  LoadBalance lb(3);
  for (int s = 0; s < 5 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 0.6, 0.9}, s);
  for (std::size_t count : {0u, 1u, 2u, 7u, 49u, 10616u}) {
    EXPECT_EQ(lb.begin(0, count), 0u);
    EXPECT_EQ(lb.begin(3, count), count);
    for (int t = 0; t < 3; ++t) EXPECT_LE(lb.begin(t, count), lb.begin(t + 1, count));
  }
  // shares in proportion: the slow thread gets the least of a large loop
  EXPECT_LT(lb.begin(2, 10000) - lb.begin(1, 10000), lb.begin(1, 10000) - lb.begin(0, 10000));
}

TEST(LoadBalance, AThreadThatDidNothingLeavesTheSharesAlone) {
  LoadBalance lb(2);
  lb.worked(0, 0.5), lb.worked(1, 0.5);
  for (int s = 0; s < 5 * LoadBalance::kWindow; ++s) {
    lb.note(0, 1.0);  // thread 1 never reports (e.g. a loop too small to split)
    end_step(lb, s);
  }
  EXPECT_DOUBLE_EQ(lb.share(0), 0.5);
}

TEST(LoadBalance, TheFloorHoldsForMoreThanTwoThreads) {
  LoadBalance lb(3);  // speed fractions 0.01 / 0.085 / 0.905: clamping the first pushed the second under
  for (int s = 0; s < 20 * LoadBalance::kWindow; ++s) run_step(lb, {0.01, 0.085, 0.905}, s);
  for (int t = 0; t < 3; ++t) EXPECT_GE(lb.share(t), 0.25 / 3 - 1e-9) << t;
  EXPECT_NEAR(lb.share(0) + lb.share(1) + lb.share(2), 1.0, 1e-12);
}

TEST(LoadBalance, PinnedSharesStay) {
  LoadBalance lb(2);
  lb.pin({0.2, 0.8});
  for (int s = 0; s < 5 * LoadBalance::kWindow; ++s) run_step(lb, {1.0, 1.0}, s);
  EXPECT_DOUBLE_EQ(lb.share(0), 0.2);
  EXPECT_EQ(lb.begin(1, 10), 2u);
}
