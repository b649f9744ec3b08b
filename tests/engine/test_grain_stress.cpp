// The per-grain contact forces and stress of engine/grain_stress.hpp (docs/physics.md, "Grain stress and
// contact forces") against closed forms: a free grain carries nothing; a grain squeezed between two spheres
// with a known overlap, along any axis, has sigma = 2 k_n delta (R - delta/2) / V n (x) n; a bond pulls its
// two grains into tension across the gap; the tangential springs (and the paper law's stored tangential
// force) give the shear; over a collapse, sum_i V_i sigma_i is the virial of the pair forces and the net
// pair force plus gravity is the kernel's force on each grain; in a settled column the mean sigma_zz of a
// horizontal layer is the weight above it, less what the walls hold, over the width. And the pass changes no
// bit of the state.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "engine/grain_stress.hpp"
#include "engine/simulation.hpp"
#include "scene.hpp"

namespace talus {
namespace {

using test::same_bits;

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// A scene placed by hand, at rest (no dashpot force), gravity off: only the contacts and bonds placed load it.
Simulation hand_scene(const Params& prm, const std::vector<std::array<double, 3>>& mobile,
                      const std::vector<std::array<double, 3>>& immobile) {
  Simulation s(prm);
  for (const auto& [x, z, r] : mobile) s.particles_mut().add(x, z, r, prm.density, Kind::Mobile);
  for (const auto& [x, z, r] : immobile) s.particles_mut().add(x, z, r, prm.density, Kind::Floor);
  s.begin_free_run();
  return s;
}

Params at_rest_params() {
  Params prm = test::no_gravity();
  prm.bo = 0;
  return prm;
}

TEST(GrainStress, AFreeGrainCarriesNothing) {
  const Simulation s = hand_scene(at_rest_params(), {{0, 0, 0.5}, {3, 0, 0.55}}, {{0, -3, 0.5}});
  const GrainLoads g = grain_loads(s);
  for (std::size_t k = 0; k < s.particles().size(); ++k) {
    EXPECT_EQ(g.fx[k], 0.0);
    EXPECT_EQ(g.fz[k], 0.0);
    EXPECT_EQ(g.contacts[k], 0);
    EXPECT_EQ(g.sxx[k], 0.0);
    EXPECT_EQ(g.sxz[k], 0.0);
    EXPECT_EQ(g.szz[k], 0.0);
  }
}

// A grain of radius R between two immobile spheres of radius Rw on the axis at angle a, each overlapping it
// by delta: two equal and opposite normal forces k_n delta, at the branch R - delta/2 from its centre.
TEST(GrainStress, AGrainSqueezedBetweenTwoSpheresAlongAnyAxis) {
  const Params prm = at_rest_params();
  const double R = 0.55, Rw = 0.5, delta = 1e-3;
  for (double a : {0.0, 0.4, std::numbers::pi / 2, 2.2}) {
    const double c = std::cos(a), sn = std::sin(a), d = R + Rw - delta;
    const Simulation s = hand_scene(prm, {{0, 0, R}}, {{d * c, d * sn, Rw}, {-d * c, -d * sn, Rw}});
    const int k = test::slot_of(s, 0);
    const GrainLoads g = grain_loads(s);
    const double sigma = 2 * prm.kn * delta * (R - delta / 2) / sphere_volume(R);  // along the axis
    const double tol = 1e-9 * sigma;
    EXPECT_NEAR(g.sxx[k], sigma * c * c, tol) << "axis " << a;
    EXPECT_NEAR(g.szz[k], sigma * sn * sn, tol) << "axis " << a;
    EXPECT_NEAR(g.sxz[k], sigma * c * sn, tol) << "axis " << a;
    EXPECT_NEAR(in_plane_pressure(g.sxx[k], g.szz[k]), sigma / 2, tol);
    EXPECT_NEAR(in_plane_shear(g.sxx[k], g.sxz[k], g.szz[k]), sigma / 2, tol);
    EXPECT_GT(g.sxx[k] + g.szz[k], 0.0) << "compression is positive";
    EXPECT_NEAR(g.fx[k], 0.0, 1e-9 * prm.kn * delta);
    EXPECT_NEAR(g.fz[k], 0.0, 1e-9 * prm.kn * delta);
    EXPECT_EQ(g.contacts[k], 2);
  }
}

// Two grains bonded across a gap g pull on each other with C along the line of centres: each is in tension,
// sigma = -C (R_i + g/2) / V_i n (x) n, with no contact.
TEST(GrainStress, ABondPullsItsGrainsIntoTensionAcrossTheGap) {
  Params prm = at_rest_params();
  prm.bo = 10;
  const double Ri = 0.5, Rj = 0.45, gap = 0.05;  // below R_c = 0.125 m: bonded at the start
  const Simulation s = hand_scene(prm, {{0, 0, Ri}, {0, Ri + Rj + gap, Rj}}, {});  // j straight above i
  ASSERT_EQ(s.bonds_intact(), 1);
  const GrainLoads g = grain_loads(s);
  const double C = prm.bond_force();
  const int i = test::slot_of(s, 0), j = test::slot_of(s, 1);
  EXPECT_NEAR(g.szz[i], -C * (Ri + gap / 2) / sphere_volume(Ri), 1e-12 * C);
  EXPECT_NEAR(g.szz[j], -C * (Rj + gap / 2) / sphere_volume(Rj), 1e-12 * C);
  for (int k : {i, j}) {
    EXPECT_NEAR(g.sxx[k], 0.0, 1e-12 * C);
    EXPECT_NEAR(g.sxz[k], 0.0, 1e-12 * C);
    EXPECT_EQ(g.contacts[k], 0);
  }
  EXPECT_NEAR(g.fz[i], C, 1e-9 * C);  // i is pulled up toward j, j down toward i
  EXPECT_NEAR(g.fz[j], -C, 1e-9 * C);
}

// The tangential springs of two contacts on the x axis: forces k_t xi along t = +z on the right contact and
// -z on the left, at the branch a = R - delta/2: sigma_xz = -a k_t (xi1 + xi2) / (2 V), the net force
// k_t (xi1 - xi2) along z. Under the paper's law the tangential force is the one the pair stored.
TEST(GrainStress, TheTangentialForcesGiveTheShear) {
  for (bool paper : {false, true}) {
    Params prm = at_rest_params();
    if (paper) prm.tangential_law = kPaperLaw;
    const double R = 0.5, delta = 1e-3, d = 2 * R - delta;
    Simulation s = hand_scene(prm, {{0, 0, R}}, {{d, 0, R}, {-d, 0, R}});
    const int k = test::slot_of(s, 0), right = test::slot_of(s, 1);
    ASSERT_EQ(s.pairs().size(), 2u);
    const double f1 = 2e4, f2 = -5e3;  // the tangential force on the grain, along +z at the right contact
    for (std::size_t q = 0; q < 2; ++q) {
      const bool is_right = s.pairs().first()[q] == right || s.pairs().second()[q] == right;
      // right contact: t = +z seen from the grain; left: t = -z, so f along -z is -f2 along t
      const double ft_t = is_right ? f1 : -f2;
      if (paper)
        s.pairs_mut().last_force_mut()[2 * q] = ft_t, s.pairs_mut().spring_mut()[q] = 1.0;  // u_t: not read
      else
        s.pairs_mut().spring_mut()[q] = ft_t / prm.kt();
    }
    const GrainLoads g = grain_loads(s);
    const double a = R - delta / 2, V = sphere_volume(R);
    // l_x f_z: a f1 on the right, (-a)(f2) on the left
    EXPECT_NEAR(g.sxz[k], -(a * f1 - a * f2) / (2 * V), 1e-9 * std::fabs(f1) / V) << (paper ? "paper" : "spring");
    EXPECT_NEAR(g.sxx[k], 2 * prm.kn * delta * a / V, 1e-9 * prm.kn * delta / V);
    EXPECT_NEAR(g.szz[k], 0.0, 1e-9 * prm.kn * delta / V);
    EXPECT_NEAR(g.fz[k], f1 + f2, 1e-9 * std::fabs(f1));
  }
}

// A small collapse with bonds, friction and walls, caught at a few instants.
class Collapse : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Params prm;
    prm.particles = 60, prm.bo = 2, prm.dt_factor = 0.03, prm.settle_rest_velocity = 0.01;
    sim_ = new Simulation(prm);
    sim_->build_column();
    ASSERT_EQ(sim_->settle({}), Outcome::AtRest);
    sim_->release();
  }
  static void TearDownTestSuite() { delete sim_; }
  static Simulation* sim_;
};
Simulation* Collapse::sim_ = nullptr;

// sum_i V_i sigma_i over every particle (grains and the immobile spheres, which take the wall's share) is
// the virial of the pair forces, -sum_pairs (r_j - r_i) (x) f_i: the two branches of a pair add up to d.
TEST_F(Collapse, TheStressesSumToTheVirialOfThePairForces) {
  for (int instant = 0; instant < 4; ++instant) {
    sim_->step(300);
    const Particles& p = sim_->particles();
    const GrainLoads g = grain_loads(*sim_);
    double sum[3] = {0, 0, 0}, virial[3] = {0, 0, 0}, scale = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double V = sphere_volume(p.radius[k]);
      sum[0] += V * g.sxx[k], sum[1] += V * g.sxz[k], sum[2] += V * g.szz[k];
    }
    int contacts = 0;
    for (std::size_t q = 0; q < sim_->pairs().size(); ++q) {
      const PairForce f = present_pair_force(p, sim_->pairs(), sim_->params(), TangentialLaw::Spring, q);
      if (!f.touching && !sim_->pairs().bonded()[q]) continue;
      contacts += f.touching;
      const double rx = f.d * f.nx, rz = f.d * f.nz;
      virial[0] -= rx * f.fx, virial[1] -= 0.5 * (rx * f.fz + rz * f.fx), virial[2] -= rz * f.fz;
      scale += std::fabs(f.d * std::hypot(f.fx, f.fz));
    }
    ASSERT_GT(contacts, 60);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], virial[c], 1e-13 * scale) << "component " << c;
  }
}

// Each grain's net pair force plus its weight is the force the kernel summed for it. The kernel's dashpot
// read the velocities predicted at the step's start, u = v + dt F / m: given those, the diagnostic's forces
// are the kernel's bit for bit (the same law, summed in the same pair order). Given the whole-step
// velocities, as in a snapshot, they differ by the dashpot on v - u, dt/2 times the change of acceleration
// over the step; and the count of contacts is that of the touching pairs.
TEST_F(Collapse, TheNetForceIsTheKernelsForce) {
  const Params& prm = sim_->params();
  for (int instant = 0; instant < 3; ++instant) {
    sim_->step(200);
    std::vector<double> ux, uz;  // by permanent id
    {
      const Particles& p = sim_->particles();
      ux.resize(*std::max_element(p.id.begin(), p.id.end()) + 1), uz.resize(ux.size());
      for (std::size_t k = 0; k < p.size(); ++k)
        ux[p.id[k]] = p.vx[k] + prm.dt() * p.fx[k] * p.inv_mass[k], uz[p.id[k]] = p.vz[k] + prm.dt() * p.fz[k] * p.inv_mass[k];
    }
    sim_->step(1);
    const Particles& p = sim_->particles();
    Particles predicted = p;
    for (std::size_t k = 0; k < p.size(); ++k) predicted.vx[k] = ux[p.id[k]], predicted.vz[k] = uz[p.id[k]];
    const GrainLoads kernel = grain_loads(predicted, sim_->pairs(), prm, TangentialLaw::Spring);
    const GrainLoads g = grain_loads(*sim_);
    double dashpot = 0;  // the largest difference that the velocities make, against gamma |v - u| per contact
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (!p.mobile(k)) continue;
      EXPECT_TRUE(same_bits(std::vector<double>{kernel.fx[k], kernel.fz[k] - p.mass[k] * prm.gravity},
                            std::vector<double>{p.fx[k], p.fz[k]}))
          << "grain " << p.id[k] << ": " << kernel.fx[k] << " " << p.fx[k];
      int touching = 0;
      double bound = 0;
      for (std::size_t q = 0; q < sim_->pairs().size(); ++q) {
        const int32_t i = sim_->pairs().first()[q], j = sim_->pairs().second()[q];
        if (i != int32_t(k) && j != int32_t(k)) continue;
        const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
        const double rsum = p.radius[i] + p.radius[j];
        if (dx * dx + dz * dz >= rsum * rsum) continue;
        ++touching;
        for (int32_t m : {i, j})
          bound += prm.gamma() * std::hypot(p.vx[m] - predicted.vx[m], p.vz[m] - predicted.vz[m]);
      }
      EXPECT_EQ(g.contacts[k], touching);
      const double off = std::hypot(g.fx[k] - kernel.fx[k], g.fz[k] - kernel.fz[k]);
      EXPECT_LE(off, bound * (1 + 1e-9) + 1e-9) << "grain " << p.id[k];
      dashpot = std::max(dashpot, off);
    }
    std::printf("instant %d: the whole-step velocities move a grain's net force by up to %.3g N (m0 g = %.4g N)\n",
                instant, dashpot, prm.m0() * prm.gravity);
  }
}

TEST_F(Collapse, TheDiagnosticChangesNoBitOfTheState) {
  std::stringstream before, after;
  sim_->save(before);
  (void)grain_loads(*sim_);
  sim_->save(after);
  EXPECT_TRUE(before.str() == after.str());
  // and a run that calls it at every step ends in the same state as one that never does
  std::stringstream ckpt(before.str());
  Simulation twin = Simulation::load(ckpt);
  for (int s = 0; s < 50; ++s) sim_->step(1), (void)grain_loads(*sim_);
  twin.step(50);
  test::expect_same_state(*sim_, twin);
}

// A settled column between its walls: the grains whose centres lie in a horizontal layer [z1, z2) carry,
// on average over the layer's area L0 (z2 - z1), sigma_zz = F(z) / L0 at mid-layer, F(z) the weight of the
// grains above z less the vertical force the wall and floor spheres exert on them (with friction the walls hold
// part of the weight: Janssen). The tolerance is the packing's: the layer counts each grain whole, so the
// contacts that carry F across its bounds lie anywhere within a grain diameter 2 R_max of z1 and z2, which
// moves the layer's sum by up to 2 R_max (F(z1) + F(z2)); a wrong volume, branch or sign is off by far more.
TEST(GrainStress, ALayerOfASettledColumnCarriesTheWeightAbove) {
  Params prm;
  prm.particles = 300;
  Simulation s(prm);
  s.build_column();
  ASSERT_EQ(s.settle({}), Outcome::AtRest);
  const Particles& p = s.particles();
  const GrainLoads g = grain_loads(s);
  double right = 1e300, top = 0, wall_share = 0, weight = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.kind[k] == Kind::RightWall) right = std::min(right, p.x[k] - p.radius[k]);
    if (p.mobile(k)) top = std::max(top, p.z[k] + p.radius[k]), weight += p.mass[k] * prm.gravity;
  }
  const double L0 = right;  // the left wall's inner face is x = 0
  // F(z): the weight of the grains with centres above z, less the walls' vertical force on them
  auto carried = [&](double z) {
    double f = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.mobile(k) && p.z[k] >= z) f += p.mass[k] * prm.gravity;
    for (std::size_t q = 0; q < s.pairs().size(); ++q) {
      const int32_t i = s.pairs().first()[q], j = s.pairs().second()[q];
      const bool wi = p.kind[i] == Kind::LeftWall || p.kind[i] == Kind::RightWall;
      const bool wj = p.kind[j] == Kind::LeftWall || p.kind[j] == Kind::RightWall;
      if (wi == wj) continue;
      const PairForce pf = present_pair_force(p, s.pairs(), prm, TangentialLaw::Spring, q);
      const int32_t grain = wi ? j : i;
      if (p.z[grain] >= z) f -= wi ? -pf.fz : pf.fz;  // the force on the grain
    }
    return f;
  };
  const double r_max = prm.r_max();
  wall_share = 1 - carried(0) / weight;
  // the column as a whole: the floor holds the rest of the weight, less what still accelerates it (a settled
  // column still rings at the contacts' frequency: tiny speeds, accelerations of a few per mille of g)
  double floor_share = 0, moving = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.mobile(k)) moving += p.fz[k] / weight;
  for (std::size_t q = 0; q < s.pairs().size(); ++q) {
    const int32_t i = s.pairs().first()[q], j = s.pairs().second()[q];
    if ((p.kind[i] == Kind::Floor) == (p.kind[j] == Kind::Floor)) continue;
    const double fz = present_pair_force(p, s.pairs(), prm, TangentialLaw::Spring, q).fz;
    floor_share += (p.kind[i] == Kind::Floor ? -fz : fz) / weight;
  }
  std::printf("column L0 %.2f m, H0 %.2f m: the walls hold %.2f %% of the weight, the floor %.2f %%, the net force "
              "on the grains is %.2f %% of it\n", L0, top, 100 * wall_share, 100 * floor_share, 100 * moving);
  EXPECT_NEAR(wall_share + floor_share - 1.0, moving, 1e-6);  // (the dashpot read other velocities: above)
  const int layers = 3;
  for (int l = 0; l < layers; ++l) {
    const double z1 = top * l / layers, z2 = top * (l + 1) / layers;
    double sum = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.mobile(k) && p.z[k] >= z1 && p.z[k] < z2) sum += sphere_volume(p.radius[k]) * g.szz[k];
    const double mean = sum / (L0 * (z2 - z1));
    const double f1 = carried(z1), f2 = carried(z2);
    const double want = 0.5 * (f1 + f2) / L0;
    const double tol = 2 * r_max * (f1 + f2) / (L0 * (z2 - z1));
    std::printf("layer %.2f..%.2f m: mean sigma_zz %.5g N/m, weight above less the walls' %.5g N/m (%+.1f %%, "
                "tolerance %.0f %%)\n", z1, z2, mean, want, 100 * (mean / want - 1), 100 * tol / want);
    EXPECT_NEAR(mean, want, tol) << "layer " << l;
  }
}

}  // namespace
}  // namespace talus
