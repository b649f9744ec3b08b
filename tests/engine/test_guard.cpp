// The stability guard fires, with a message naming cause and fix, beyond the stable time step,
// and stays quiet at the default.
#include <algorithm>
#include <vector>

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

// Grains off the floor's end (docs/physics.md, "Lost grains"): a lone grain thrown far ahead is counted and the run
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
  EXPECT_NE(s.failure().find("still touching or bonded to the deposit"), std::string::npos) << s.failure();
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

// A lost grain takes its intact bonds with it (counted as broken): the neighbour-list rebuild after it
// must not find a bond missing. A bonded pair is lifted off the column's top (its other bonds break the
// normal way) and then moved, as one fragment, past the floor's end: both grains are lost in the same
// check, their bond with them, and the run goes on.
TEST(Guard, ABondedPairLostTogetherKeepsTheBondCountStraight) {
  Params p = column(0.01);
  p.bo = 5;
  p.rc_ratio = 1.0;           // a long bond range: the freed pair's bond survives its own rattling
  p.energy_growth_tol = 10.0;  // the lift adds energy on purpose (the largest allowed)
  p.max_tff = 20;              // the long bonds keep the column rattling: stop it soon (max_time)
  Simulation s(p, 1);
  s.build_column();
  ASSERT_EQ(s.settle({}), Outcome::AtRest) << s.failure();
  s.release();
  auto slot = [&](int32_t id) {
    for (std::size_t k = 0; k < s.particles().size(); ++k)
      if (s.particles().id[k] == id) return k;
    return std::size_t(-1);
  };
  auto bonds_of = [&](std::size_t k) {  // the slots k is bonded to
    std::vector<int32_t> b;
    const PairList& pl = s.pairs();
    for (std::size_t e = 0; e < pl.size(); ++e)
      if (pl.bonded()[e] && (pl.first()[e] == int32_t(k) || pl.second()[e] == int32_t(k)))
        b.push_back(pl.first()[e] == int32_t(k) ? pl.second()[e] : pl.first()[e]);
    return b;
  };
  const Particles& q = s.particles();
  std::size_t top = 0;
  for (std::size_t k = 0; k < q.size(); ++k)
    if (q.mobile(k) && (!q.mobile(top) || q.z[k] > q.z[top])) top = k;
  ASSERT_FALSE(bonds_of(top).empty()) << "the top grain has no bond";
  int32_t b_slot = bonds_of(top)[0];  // its highest bonded neighbour
  for (int32_t o : bonds_of(top)) if (q.z[o] > q.z[b_slot]) b_slot = o;
  const int32_t a = q.id[top], b = q.id[b_slot];
  for (int rep = 0; rep < 400; ++rep) {  // lift the pair, rigidly, until its only bond is the one between them
    for (int32_t id : {a, b}) {
      Particles& m = s.particles_mut();
      m.vx[slot(id)] = 0, m.vz[slot(id)] = 20.0, m.omega[slot(id)] = 0;
    }
    s.step(10);
    if (bonds_of(slot(a)) == std::vector<int32_t>{int32_t(slot(b))} &&
        bonds_of(slot(b)) == std::vector<int32_t>{int32_t(slot(a))})
      break;
  }
  ASSERT_EQ(bonds_of(slot(a)), std::vector<int32_t>{int32_t(slot(b))}) << "the pair did not come free";
  Particles& m = s.particles_mut();
  const double shift = s.column().floor_end + 20.0 * p.radius - std::min(m.x[slot(a)], m.x[slot(b)]);
  for (int32_t id : {a, b}) m.x[slot(id)] += shift, m.vx[slot(id)] = m.vz[slot(id)] = 0;
  const int64_t intact = s.bonds_intact();
  const Outcome o = s.run({});
  EXPECT_TRUE(o == Outcome::AtRest || o == Outcome::Stable || o == Outcome::MaxTime)
      << outcome_name(o) << ": " << s.failure();  // not an exception, not lost_particles
  EXPECT_EQ(s.lost(), 2);
  EXPECT_LT(s.bonds_intact(), intact);  // the pair's bond went with it
  int64_t listed = 0;
  for (std::size_t e = 0; e < s.pairs().size(); ++e) listed += s.pairs().bonded()[e];
  EXPECT_EQ(listed, s.bonds_intact());
}
