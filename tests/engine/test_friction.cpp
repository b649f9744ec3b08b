// Coulomb friction and the tangential spring, on a flat floor (an immobile sphere so large that
// its curvature is negligible over the test) under gravity.
#include <gtest/gtest.h>

#include <cmath>

#include "scene.hpp"

using namespace talus;
using namespace talus::test;

namespace {
constexpr double kBig = 1.0e4;  // floor sphere radius [m]

// A grain of radius R0 resting on the floor at its static overlap, given vx and omega.
Simulation grain_on_floor(double vx, double omega) {
  Params prm;  // paper defaults, gravity on
  Simulation s(prm);
  const double R = prm.radius, m = prm.m0();
  const double static_overlap = m * prm.gravity / prm.kn;
  s.particles_mut().add(0.0, -kBig, kBig, prm.density, Kind::Floor);
  s.particles_mut().add(0.0, R - static_overlap, R, prm.density, Kind::Mobile);
  s.particles_mut().vx[1] = vx;
  s.particles_mut().omega[1] = omega;
  s.begin_free_run();
  return s;
}
}  // namespace

TEST(Friction, SlidingGrainDeceleratesAtMuG) {
  Simulation s = grain_on_floor(1.0, 0.0);
  const Params& prm = s.params();
  const int g = slot_of(s, 1);
  s.step(100);  // let the spring reach the cap
  const double v1 = s.particles().vx[slot_of(s, 1)], t1 = s.time();
  s.step(2000);
  const double v2 = s.particles().vx[slot_of(s, 1)], t2 = s.time();
  (void)g;
  const double decel = (v1 - v2) / (t2 - t1);
  EXPECT_NEAR(decel, prm.friction * prm.gravity, 0.01 * prm.friction * prm.gravity);
}

TEST(Friction, SlidingEndsInRollingAtFiveSevenths) {
  // A sliding solid sphere spins up until v = omega R; angular momentum about the contact
  // point is conserved, so v_final = 5/7 v0 (I = 2/5 m R^2).
  Simulation s = grain_on_floor(1.0, 0.0);
  const double R = s.params().radius;
  s.step(60000);  // sliding lasts 2 v0 / (7 mu g) = 0.049 s = 4200 steps
  const int k = slot_of(s, 1);
  const double v = s.particles().vx[k], w = s.particles().omega[k];
  // Once stuck, the undamped tangential spring keeps oscillating with at most the amplitude it
  // had at the cap, xi_cap = mu m g / kt, i.e. a slip velocity up to xi_cap sqrt(3.5 kt / m)
  // (3.5 = 1 + m R^2 / I): the bottom point is at rest only up to that oscillation.
  const Params& p = s.params();
  const double xi_cap = p.friction * p.m0() * p.gravity / p.kt();
  const double slip_amplitude = xi_cap * std::sqrt(3.5 * p.kt() / p.m0());
  EXPECT_NEAR(v, 5.0 / 7.0, 0.002 + slip_amplitude);
  // rolling: v + omega * r_z = v - omega R = 0 at the bottom point, in our convention
  EXPECT_LE(std::fabs(v - w * R), 1.05 * slip_amplitude);
  EXPECT_GT(w, 0.0);
}

TEST(Friction, RollingWithoutSlippingKeepsTheSpringAtZero) {
  const double v = 0.5, R = Params().radius;
  Simulation s = grain_on_floor(v, v / R);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    s.step(10);
    for (double xi : s.pairs().spring()) worst = std::max(worst, std::fabs(xi));
  }
  const Params& prm = s.params();
  const double cap_xi = prm.friction * prm.m0() * prm.gravity / prm.kt();  // spring length at the Coulomb cap
  EXPECT_LT(worst, 1e-6 * cap_xi);
  EXPECT_NEAR(s.particles().vx[slot_of(s, 1)], v, 1e-6);
}

TEST(Friction, CoulombCapHoldsAtEveryStep) {
  Simulation s = grain_on_floor(3.0, 0.0);
  const Params& prm = s.params();
  for (int k = 0; k < 3000; ++k) {
    s.step(1);
    const Particles& p = s.particles();
    const int g = slot_of(s, 1), f = slot_of(s, 0);
    const double d = std::hypot(p.x[g] - p.x[f], p.z[g] - p.z[f]);
    const double delta = p.radius[g] + p.radius[f] - d;
    ASSERT_GT(delta, 0.0);
    // bound the normal force from above by its spring part plus the largest dashpot part
    const double fn_bound = prm.kn * delta + prm.gamma() * 1e-3;
    for (double xi : s.pairs().spring()) ASSERT_LE(prm.kt() * std::fabs(xi), prm.friction * fn_bound * (1 + 1e-12));
  }
}
