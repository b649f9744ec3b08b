// Determinism: the same inputs give bitwise the same state for 1 and 2 threads, and a run
// checkpointed and restored mid-collapse ends bitwise where an uninterrupted one does.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scene.hpp"

using namespace talus;
using talus::test::expect_same_state;

namespace {

// Small and coarse (dt_factor 0.03): these tests are about bits, not accuracy.
Params small_column() {
  Params p;
  p.particles = 120;
  p.a = 1.5;
  p.bo = 1;  // weak: bonds break during the steps below
  p.dt_factor = 0.03;
  p.quiet_tff = 1.0;
  return p;
}

// A settled and released small column (settling is shared by the tests through a copy).
const Simulation& released() {
  static Simulation s = [] {
    Simulation sim(small_column(), 1);
    sim.build_column();
    if (sim.settle({}) != Outcome::AtRest) throw std::runtime_error("settle failed: " + sim.failure());
    sim.release();
    return sim;
  }();
  return s;
}

constexpr uint64_t kSteps = 20000;

}  // namespace

TEST(Determinism, SameBitsForOneAndTwoThreads) {
  Simulation one = released(), two = released();
  one.set_threads(1);
  two.set_threads(2);
  one.step(kSteps);
  two.step(kSteps);
  EXPECT_GT(one.bonds_made() - one.bonds_intact(), 0) << "the test should break bonds";
  expect_same_state(one, two);
}

// The threads' shares follow the cores' speeds, so the split changes from run to run: the bits must
// not. Pinned splits, from one thread doing everything to an even split (the list has a few blocks).
TEST(Determinism, SameBitsForAnySplitOfTheWork) {
  Simulation one = released();
  one.set_threads(1);
  one.step(kSteps / 4);
  for (const std::vector<double>& shares : {std::vector<double>{0.2, 0.8}, {0.5, 0.5}, {0.8, 0.2}}) {
    Simulation two = released();
    two.set_threads(2);
    two.stepper().balance_mut().pin(shares);
    two.step(kSteps / 4);
    SCOPED_TRACE("shares " + std::to_string(shares[0]) + " / " + std::to_string(shares[1]));
    expect_same_state(one, two);
  }
}

// OpenMP may start a smaller team than asked (OMP_DYNAMIC, OMP_THREAD_LIMIT, or a run inside another
// parallel region, as here): the loops must still cover every pair and particle.
TEST(Determinism, ASmallerTeamThanAskedStillComputesEverything) {
  Simulation one = released(), two = released();
  one.set_threads(1);
  two.set_threads(2);
  one.step(kSteps / 4);
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    two.step(kSteps / 4);  // nested: its own regions get a team of one
  }
  expect_same_state(one, two);
}

TEST(Determinism, SettlingIsTheSameForOneAndTwoThreads) {
  Params p = small_column();
  p.particles = 40;
  Simulation one(p, 1), two(p, 2);
  one.build_column(), two.build_column();
  ASSERT_EQ(one.settle({}), Outcome::AtRest);
  ASSERT_EQ(two.settle({}), Outcome::AtRest);
  expect_same_state(one, two);
}

TEST(Determinism, RestoredRunEndsBitwiseWhereAnUninterruptedOneDoes) {
  Simulation whole = released();
  whole.step(kSteps);

  Simulation first = released();
  first.step(kSteps / 3);
  std::stringstream ckpt;
  first.save(ckpt);
  Simulation resumed = Simulation::load(ckpt, 2);
  resumed.step(kSteps - kSteps / 3);
  expect_same_state(whole, resumed);
}

TEST(Determinism, RestoredCollapseReachesTheSameOutcome) {
  Params p = small_column();
  p.particles = 40;
  p.bo = 0;
  RunControl none;
  Simulation whole(p, 1);
  const Outcome o = whole.run(none);
  ASSERT_FALSE(outcome_is_failure(o)) << whole.failure();

  // pause at several ticks, save and restore each time
  Simulation part(p, 1);
  int restores = 0;
  const Outcome q = talus::test::run_through_checkpoints(part, 5000, /*alternate_threads=*/true, restores);
  EXPECT_GT(restores, 3);
  EXPECT_EQ(q, o);
  expect_same_state(whole, part);
}

TEST(Determinism, LoadRejectsGarbage) {
  std::stringstream junk("this is not a checkpoint at all, just text");
  EXPECT_THROW(Simulation::load(junk), std::runtime_error);
  std::stringstream good;
  released().save(good);
  std::string s = good.str();
  std::stringstream truncated(s.substr(0, s.size() / 2));
  EXPECT_THROW(Simulation::load(truncated), std::runtime_error);
}

// A checkpoint carries the engine revision its run was released under (the store records it). One
// written before the field existed (before commit 36daeb9) was written by revision 1: a run it holds past its
// release keeps revision 1; a column not yet released will be released by this code.
TEST(Determinism, ACheckpointKeepsTheRevisionItsRunWasReleasedUnder) {
  auto strip_revision = [](const std::string& s) {  // the sections from "REVISION" on, as revision 1 wrote none
    EXPECT_NE(s.rfind("REVISION"), std::string::npos);
    return talus::test::without_sections_from(s, "REVISION");
  };
  const Simulation& collapsing = released();
  EXPECT_EQ(collapsing.engine_revision(), kEngineRevision);
  std::stringstream now;
  collapsing.save(now);
  std::stringstream again(now.str()), old(strip_revision(now.str()));
  const Simulation back = Simulation::load(again);
  EXPECT_EQ(back.engine_revision(), kEngineRevision);
  expect_same_state(collapsing, back);
  // a collapse of revision 1 (no REVISION section) ran under a stop rule this code cannot continue
  EXPECT_THROW(Simulation::load(old), std::runtime_error);

  Params p = small_column();
  p.particles = 40;
  Simulation settled(p, 1);
  settled.build_column();
  ASSERT_EQ(settled.settle({}), Outcome::AtRest);
  std::stringstream s;
  settled.save(s);
  std::stringstream s_old(strip_revision(s.str()));
  Simulation later = Simulation::load(s_old);
  EXPECT_EQ(later.engine_revision(), kEngineRevision);  // released here, by this code
  later.release();
  EXPECT_EQ(later.engine_revision(), kEngineRevision);
}
