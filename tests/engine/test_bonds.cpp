// Tensile bonds: equilibrium overlap C/kn, breaking at the first step with gap > R_c, never
// re-formed, and never made with wall or floor particles.
#include <gtest/gtest.h>

#include <cmath>

#include "scene.hpp"

using namespace talus;
using namespace talus::test;

namespace {
Simulation bonded_pair(double bo, double v_apart) {
  Params prm;
  prm.bo = bo;
  Simulation s(prm);
  const double R = prm.radius;
  // gravity would make the pair fall: the pair floats, gravity is cancelled by construction
  // below by giving both grains the same fall (gravity acts equally on equal masses).
  s.particles_mut().add(0.0, 0.0, R, prm.density, Kind::Mobile);
  s.particles_mut().add(2 * R, 0.0, R, prm.density, Kind::Mobile);
  s.particles_mut().vx[0] = -v_apart;
  s.particles_mut().vx[1] = v_apart;
  s.begin_free_run();
  return s;
}
}  // namespace

TEST(Bonds, BondedPairAtRestSitsAtOverlapCOverKn) {
  Simulation s = bonded_pair(50, 0.0);
  ASSERT_EQ(s.bonds_made(), 1);
  s.step(20000);  // about 200 collision times: the dashpot has damped the oscillation
  const Params& prm = s.params();
  const double want = prm.bond_force() / prm.kn;
  EXPECT_NEAR(-gap(s, 0, 1), want, 1e-6 * want);
  EXPECT_EQ(s.bonds_intact(), 1);
}

TEST(Bonds, BreaksAtTheFirstStepBeyondRcAndNeverReforms) {
  Simulation s = bonded_pair(1.0, 2.0);
  const double rc = s.params().bond_range();
  bool broke = false;
  for (int k = 0; k < 200000 && !broke; ++k) {
    const double g_before = gap(s, 0, 1);
    s.step(1);
    const double g_after = gap(s, 0, 1);
    if (s.bonds_intact() == 0) {
      broke = true;
      EXPECT_GT(g_after, rc);      // broke only once past R_c ...
      EXPECT_LE(g_before, rc);     // ... and at the first step past it
    } else {
      ASSERT_LE(g_after, rc);
    }
  }
  ASSERT_TRUE(broke);
  EXPECT_NEAR(s.energy().broken, s.params().bond_force() * rc, 0.01 * s.params().bond_force() * rc);
  // send them back into contact: no bond forms again
  Particles& p = s.particles_mut();
  for (std::size_t k = 0; k < p.size(); ++k) p.vx[k] = -p.vx[k];
  double closest = 1e9;
  for (int k = 0; k < 30000; ++k) {
    s.step(1);
    closest = std::min(closest, gap(s, 0, 1));
    ASSERT_EQ(s.bonds_intact(), 0);
    for (uint8_t b : s.pairs().bonded()) ASSERT_EQ(b, 0);
  }
  EXPECT_LT(closest, 0.0);  // they did collide again, well within bonding range
}

TEST(Bonds, WallAndFloorParticlesAreNeverBonded) {
  Params prm;
  prm.particles = 60;
  prm.a = 1.0;
  prm.bo = 20;
  Simulation s(prm);
  s.build_column();
  ASSERT_EQ(s.settle({}), Outcome::AtRest);
  s.release();
  EXPECT_GT(s.bonds_made(), 60);  // a settled packing: about 2-3 bonds per grain
  const Particles& p = s.particles();
  const auto& f = s.pairs().first();
  const auto& q = s.pairs().second();
  int64_t bonded = 0, touching_walls = 0;
  for (std::size_t k = 0; k < s.pairs().size(); ++k) {
    if (!p.mobile(f[k]) || !p.mobile(q[k])) {
      ++touching_walls;
      EXPECT_EQ(s.pairs().bonded()[k], 0);
    }
    bonded += s.pairs().bonded()[k];
  }
  EXPECT_GT(touching_walls, 0);
  EXPECT_EQ(bonded, s.bonds_made());
}
