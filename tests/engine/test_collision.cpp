// Binary collisions against the closed forms of the linear spring-dashpot (paper A4, A6):
// restitution and contact duration, for an m0 particle on an immobile one and for two free ones.
#include <gtest/gtest.h>

#include <cmath>

#include "scene.hpp"

using namespace talus;
using namespace talus::test;

namespace {

struct Collision {
  double restitution;  // -v_rel,after / v_rel,before along the line of centres
  double duration;     // time between the gap crossing zero inwards and outwards [s]
};

// Particle 0 (mobile, R0) moves at v0 towards particle 1 (immobile or mobile, R0) along x.
Collision collide(double dt_factor, bool partner_mobile) {
  Params prm = no_gravity(dt_factor);
  Simulation s(prm);
  const double R = prm.radius, v0 = 1.0, start_gap = 0.01;
  s.particles_mut().add(0.0, 0.0, R, prm.density, Kind::Mobile);
  s.particles_mut().add(2 * R + start_gap, 0.0, R, prm.density, partner_mobile ? Kind::Mobile : Kind::Floor);
  s.particles_mut().vx[0] = v0;
  s.begin_free_run();
  const double dt = prm.dt();
  double g_prev = gap(s, 0, 1), t_in = -1, t_out = -1;
  for (int k = 0; k < 10'000'000 && t_out < 0; ++k) {
    s.step(1);
    const double g = gap(s, 0, 1);
    const double t = s.time();
    // linear interpolation of the crossing inside the step
    if (g_prev >= 0 && g < 0) t_in = t - dt * g / (g - g_prev);
    if (g_prev < 0 && g >= 0) t_out = t - dt * g / (g - g_prev);
    g_prev = g;
  }
  const Particles& p = s.particles();
  const int a = slot_of(s, 0), b = slot_of(s, 1);
  const double v_rel_after = p.vx[b] - p.vx[a];
  return {v_rel_after / v0, t_out - t_in};
}

// Closed form for effective mass m: e = exp(-pi b / sqrt(1-b^2)), tau = pi sqrt(m/kn)/sqrt(1-b^2).
Collision closed_form(double m_eff) {
  const Params p;
  const double b = p.gamma() / (2.0 * std::sqrt(m_eff * p.kn));
  return {std::exp(-M_PI * b / std::sqrt(1 - b * b)), M_PI * std::sqrt(m_eff / p.kn) / std::sqrt(1 - b * b)};
}

}  // namespace

TEST(Collision, MobileOnImmobileMatchesPaperAtDefaultStep) {
  const Collision c = collide(0.01, false);
  const Params p;
  EXPECT_NEAR(c.restitution, 0.45, 0.01 * 0.45);
  EXPECT_NEAR(c.duration, p.tau_c(), 0.01 * p.tau_c());
}

TEST(Collision, MobileOnImmobileConvergesAsStepShrinks) {
  const Params p;
  const Collision coarse = collide(0.01, false), fine = collide(0.001, false);
  EXPECT_NEAR(fine.restitution, 0.45, 0.001 * 0.45);
  EXPECT_NEAR(fine.duration, p.tau_c(), 0.001 * p.tau_c());
  EXPECT_LT(std::fabs(fine.restitution - 0.45), std::fabs(coarse.restitution - 0.45));
}

TEST(Collision, TwoFreeParticlesUseReducedMass) {
  const Params p;
  const Collision want = closed_form(0.5 * p.m0());
  EXPECT_NEAR(want.restitution, 0.311, 0.001);  // docs/physics.md, "Contact law"
  const Collision c = collide(0.01, true), fine = collide(0.001, true);
  EXPECT_NEAR(c.restitution, want.restitution, 0.01 * want.restitution);
  EXPECT_NEAR(c.duration, want.duration, 0.01 * want.duration);
  EXPECT_NEAR(fine.restitution, want.restitution, 0.001 * want.restitution);
  EXPECT_NEAR(fine.duration, want.duration, 0.001 * want.duration);
}

TEST(Collision, MomentumConservedBetweenFreeParticles) {
  Params prm = no_gravity();
  Simulation s(prm);
  s.particles_mut().add(0.0, 0.0, 0.45, prm.density, Kind::Mobile);
  s.particles_mut().add(1.0, 0.3, 0.55, prm.density, Kind::Mobile);
  s.particles_mut().vx[0] = 2.0;
  s.begin_free_run();
  const auto momentum = [&] {
    const Particles& p = s.particles();
    return std::pair{p.mass[0] * p.vx[0] + p.mass[1] * p.vx[1], p.mass[0] * p.vz[0] + p.mass[1] * p.vz[1]};
  };
  const auto [px0, pz0] = momentum();
  s.step(2000);
  const auto [px1, pz1] = momentum();
  EXPECT_NEAR(px1, px0, 1e-9 * std::fabs(px0));
  EXPECT_NEAR(pz1, pz0, 1e-9 * std::fabs(px0));
  EXPECT_GT(std::fabs(s.particles().vz[0]), 0.01);  // the oblique impact deflected it
}
