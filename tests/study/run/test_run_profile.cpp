// Where a run's wall time goes (study/run/run_profile.hpp, docs/store.md "profile/"): the timer gives each
// phase its wall and core seconds and steps, survives a checkpoint, and splits the collapse at the sample
// from which the outcome stays within the stop rule's tolerances (the tail); a real run's file holds the
// profile (tests/cli/test_profile.cpp).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "study/run/run_job.hpp"
#include "study/run/run_profile.hpp"
#include "study/store/store.hpp"
#include "profile_phase.hpp"

namespace fs = std::filesystem;
using namespace talus;

namespace {

void busy_for(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

using talus_test::phase;

// A collapse whose front moves until t = 5 and then stays put (a deposit that rings within tolerance).
TimeSeries moving_then_still(std::size_t n, std::size_t still_from) {
  TimeSeries s;
  for (std::size_t i = 0; i < n; ++i) {
    s.t.push_back(double(i));
    s.front.push_back(i < still_from ? 10.0 * double(i) : 10.0 * double(still_from) + 1e-3 * double(i % 2));
    s.height.push_back(5.0);
    s.phi.push_back(0.5);
    s.fragments.push_back(7);
  }
  return s;
}

}  // namespace

TEST(RunProfile, TheTailStartsWhereTheOutcomeLastMovedBeyondItsTolerance) {
  Params p;
  const double L0 = 10, H0 = 10;  // tol_eta L0 = 0.2 m, tol_height H0 = 0.1 m
  EXPECT_EQ(outcome_settled_from(moving_then_still(12, 5), p, L0, H0), 5u);
  // Phi moving late moves the start too; a fragment count within tol_fragments does not
  TimeSeries s = moving_then_still(12, 5);
  s.phi[8] = 0.5 + 2 * p.tol_phi;
  EXPECT_EQ(outcome_settled_from(s, p, L0, H0), 9u);
  s = moving_then_still(12, 5);
  s.fragments[9] = 7 + 1;  // 1 of 8: beyond tol_fragments = 1 %
  EXPECT_EQ(outcome_settled_from(s, p, L0, H0), 10u);
  // an outcome that never moved: all of it is tail; none measured: no tail
  EXPECT_EQ(outcome_settled_from(moving_then_still(6, 0), p, L0, H0), 0u);
  EXPECT_EQ(outcome_settled_from(TimeSeries{}, p, L0, H0), 0u);
}

TEST(RunProfile, PhasesGetTheirWallCoreSecondsAndStepsAndSurviveACheckpoint) {
  RunTimer t(100, 1);
  {
    RunTimer::Scope s(t, RunTimer::Checkpoints);
    busy_for(0.03);
  }
  EXPECT_EQ(t.phase(), RunTimer::Setup) << "back to the phase before the scope";
  t.set_threads(2);
  t.enter(RunTimer::Collapse);
  t.begin_steps(0);
  busy_for(0.03);
  t.count_steps(40);
  const std::string saved = t.save();

  RunTimer resumed(100, 1);
  ASSERT_TRUE(resumed.load(saved));
  EXPECT_FALSE(resumed.load("not a profile"));
  EXPECT_EQ(resumed.threads_max(), 2);
  RunResult none;
  const auto p = resumed.profile(none, Params{});
  ASSERT_EQ(p.size(), std::size_t(RunTimer::kPhases));
  EXPECT_GE(phase(p, "checkpoints").wall_s, 0.025);
  const PhaseTime& c = phase(p, "collapse");
  EXPECT_GE(c.wall_s, 0.025);
  EXPECT_NEAR(c.core_s, 2 * c.wall_s, 1e-9) << "two threads: two core-seconds a second";
  EXPECT_EQ(c.particle_steps, 40.0 * 100);
  EXPECT_EQ(phase(p, "tail").wall_s, 0.0) << "no series: no tail";
}

TEST(RunProfile, StateFilesCarryTheProfileAndOldOnesStillRead) {
  StateFile s;
  s.kind = "checkpoint", s.id = "x", s.simulation = "sim", s.recorder = "rec", s.profile = "prof";
  auto back = unpack_state(pack_state(s), "checkpoint", "x", nullptr);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->profile, "prof");
  EXPECT_EQ(back->capture, "");
  s.profile.clear();  // the format from before the profile
  back = unpack_state(pack_state(s), "checkpoint", "x", nullptr);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->profile, "");
  EXPECT_EQ(back->recorder, "rec");
}
