// The stability guard fires, with a message naming cause and fix, beyond the stable time step,
// and stays quiet at the default.
#include <gtest/gtest.h>

#include "engine/simulation.hpp"

using namespace talus;

namespace {
Params column(double dt_factor) {
  Params p;
  p.particles = 60;
  p.a = 1.0;
  p.dt_factor = dt_factor;
  p.quiet_tff = 1.0;
  return p;
}
}  // namespace

TEST(Guard, FiresBeyondTheStableTimeStep) {
  Simulation s(column(0.8), 1);
  const Outcome o = s.run({});
  EXPECT_EQ(o, Outcome::Unstable);
  EXPECT_NE(s.failure().find("dt_factor"), std::string::npos) << s.failure();
}

TEST(Guard, QuietAtTheDefaultTimeStep) {
  Simulation s(column(0.01), 1);
  const Outcome o = s.run({});
  EXPECT_TRUE(o == Outcome::AtRest || o == Outcome::Stable) << outcome_name(o) << ": " << s.failure();
  EXPECT_EQ(s.failure(), "");
  EXPECT_EQ(s.lost(), 0);
}

TEST(Guard, TooSoftContactsAreCalledOut) {
  Params p = column(0.01);
  p.kn = 1e5;  // overlaps of many R0 under the column's weight
  Simulation s(p, 1);
  const Outcome o = s.run({});
  EXPECT_EQ(o, Outcome::Unstable);
  EXPECT_NE(s.failure().find("kn"), std::string::npos) << s.failure();
}

// Grains off the floor's end (DESIGN §3.2): a lone grain thrown far ahead is counted and the run
// goes on; a deposit that reaches the end (grains leaving while touching others) fails the run.
TEST(Guard, ALoneGrainOffTheFloorIsCountedNotFatal) {
  Params p = column(0.01);
  p.energy_growth_tol = 1.0;  // the throw below adds energy on purpose
  Simulation s(p, 1);
  s.build_column();
  ASSERT_EQ(s.settle({}), Outcome::AtRest) << s.failure();
  s.release();
  Particles& q = s.particles_mut();
  std::size_t top = 0;
  for (std::size_t k = 0; k < q.size(); ++k)
    if (q.mobile(k) && (!q.mobile(top) || q.z[k] > q.z[top])) top = k;
  q.vx[top] = 40.0, q.vz[top] = 10.0;  // lands ~100 m ahead; the floor ends at ~43 m
  const int32_t thrown = q.id[top];     // slots are reordered at rebuilds; ids are permanent
  const Outcome o = s.run({});
  EXPECT_TRUE(o == Outcome::AtRest || o == Outcome::Stable) << outcome_name(o) << ": " << s.failure();
  EXPECT_EQ(s.lost(), 1);
  EXPECT_EQ(s.failure(), "");
  for (std::size_t k = 0; k < s.particles().size(); ++k)
    EXPECT_EQ(s.particles().kind[k] == Kind::Lost, s.particles().id[k] == thrown) << "slot " << k;
}

TEST(Guard, ADepositSpillingOffTheFloorFailsTheRun) {
  Params p = column(0.01);
  p.floor_margin = 0.1;  // the floor ends a quarter of a runout past the column
  Simulation s(p, 1);
  const Outcome o = s.run({});
  EXPECT_EQ(o, Outcome::LostParticles) << outcome_name(o);
  EXPECT_GT(s.lost(), 0);
  EXPECT_NE(s.failure().find("raise floor_margin"), std::string::npos) << s.failure();
  EXPECT_NE(s.failure().find("still touching the deposit"), std::string::npos) << s.failure();
}

// At the measured time-step edge (docs/stability.md: the largest stable dt_factor is ~0.09 with damping;
// for this 60-grain column it lies between 0.10 and 0.11): quiet just inside, stopped just past it.
TEST(Guard, QuietJustInsideTheTimeStepEdgeAndFiresJustPastIt) {
  Simulation inside(column(0.08), 1);
  const Outcome o = inside.run({});
  EXPECT_TRUE(o == Outcome::AtRest || o == Outcome::Stable) << outcome_name(o) << ": " << inside.failure();
  EXPECT_EQ(inside.failure(), "");
  Simulation past(column(0.12), 1);
  EXPECT_EQ(past.run({}), Outcome::Unstable);
  EXPECT_NE(past.failure().find("dt_factor"), std::string::npos) << past.failure();
}
