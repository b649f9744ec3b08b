// Energy conservation without dissipation (gamma = 0, mu = 0): a dense gas of colliding grains
// in a box of immobile spheres. Velocity Verlet is second order: halving dt divides the error by ~4.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.hpp"
#include "scene.hpp"

using namespace talus;
using namespace talus::test;

namespace {

// max |E(t) - E(0)| / E(0) over `duration` seconds.
double energy_drift(double dt_factor, double duration) {
  Params prm = no_gravity(dt_factor);
  prm.restitution = 1.0;  // beta = 0: gamma = 0
  prm.friction = 0.0;
  Simulation s(prm);
  Particles& p = s.particles_mut();
  const double R = prm.radius, box = 16.0;  // 16 x 16 m box
  Rng rng(7);
  for (int ix = 0; ix < 12; ++ix)
    for (int iz = 0; iz < 12; ++iz) {
      p.add(1.0 + ix * 1.2 + rng.uniform(-0.05, 0.05), 1.0 + iz * 1.2, rng.uniform(0.85, 1.15) * R, prm.density,
            Kind::Mobile);
      p.vx.back() = rng.uniform(-3, 3);
      p.vz.back() = rng.uniform(-3, 3);
    }
  for (double t = -R; t <= box + R; t += 2 * R) {
    p.add(t, -R, R, prm.density, Kind::Floor), p.add(t, box + R, R, prm.density, Kind::Floor);
    p.add(-R, t, R, prm.density, Kind::Floor), p.add(box + R, t, R, prm.density, Kind::Floor);
  }
  s.begin_free_run();
  const double e0 = s.energy().total();
  const auto steps = static_cast<uint64_t>(std::llround(duration / prm.dt()));
  double worst = 0;
  for (uint64_t k = 0; k < steps; k += 50) {
    s.step(50);
    worst = std::max(worst, std::fabs(s.energy().total() - e0) / e0);
  }
  return worst;
}

}  // namespace

TEST(Energy, NoDriftWithoutDissipationOver1e5Steps) {
  const double duration = 1e5 * Params().tau_c() * 0.01;  // 1e5 steps at dt = tau_c / 100
  const double err = energy_drift(0.01, duration);
  EXPECT_LT(err, 1e-4);
  EXPECT_GT(err, 0.0);
  const double err_half = energy_drift(0.005, duration);
  const double ratio = err / err_half;
  RecordProperty("error_dt", std::to_string(err));
  RecordProperty("ratio", std::to_string(ratio));
  EXPECT_GT(ratio, 3.0);  // second order: ~4
  EXPECT_LT(ratio, 5.5);
}
