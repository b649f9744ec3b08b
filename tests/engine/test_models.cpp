// The model choices (docs/physics.md, "Model choices"): each against its defining behaviour.
// - tangential_law: paper, eqs. 2-3 read literally: the force is min(k_t u_t, mu F_n) along the present slip
//   (the law on one pair); a grain wedged in a groove creeps at a speed proportional to dt under it, and
//   not at all under the spring; its energy budget closes (its friction's work is all heat).
// - friction_cap: net: a pulled bonded pair slides at mu (f_n - C), below the contact cap mu f_n.
// - release: after_rest: the bonded column's wait inside its walls ends at the first check where the
//   settling criterion holds.
// - every variant: the same bits on 1 and 2 threads and across a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "engine/contact_law.hpp"
#include "engine/simulation.hpp"
#include "scene.hpp"

using namespace talus;
using namespace talus::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

ContactConstants paper_constants(double bond_force = 0.0) {
  Params p;
  const double kt = p.kt();
  return {p.kn, kt, p.gamma(), p.friction, bond_force, p.bond_range(), p.dt(), 1.0 / kt};
}

// A pair touching along x (n = +x, t = +z) with overlap `overlap`, j sliding along t at vt relative to i.
template <TangentialLaw L, FrictionCap C>
PairOutcome slide(const ContactConstants& c, double overlap, double vt, double& xi, double* last, uint8_t& bonded) {
  const double r = 0.5, d = 2 * r - overlap;
  return pair_law<L, C>(c, d, 0.0, 0.0, vt, 0.0, 0.0, r, r, 0.0, 0.0, xi, last, bonded);
}

}  // namespace

TEST(PaperLaw, TheForceIsMinOfKtTimesTheSlipLengthAndTheCapAlongThePresentSlip) {
  const ContactConstants c = paper_constants();
  const double overlap = 1e-4, fn = c.kn * overlap, cap = c.mu * fn;  // no normal speed: no dashpot
  double u = 0, last[2] = {0, 0};  // the last step's tangential and dashpot forces
  uint8_t bond = 0;
  // slip one way, then back: u_t grows by |v_t| dt each step whatever the direction
  const double v = 0.3, step = v * c.dt;
  PairOutcome o = slide<TangentialLaw::Paper, FrictionCap::Contact>(c, overlap, v, u, last, bond);
  EXPECT_DOUBLE_EQ(u, step);
  EXPECT_DOUBLE_EQ(o.ft, c.kt * step);  // on i along +t: dragged along by j's slip
  o = slide<TangentialLaw::Paper, FrictionCap::Contact>(c, overlap, -v, u, last, bond);
  EXPECT_DOUBLE_EQ(u, 2 * step);
  EXPECT_DOUBLE_EQ(o.ft, -c.kt * 2 * step);  // the sign of the present slip, the magnitude of the whole slip
  // no slip: no force (no static friction)
  o = slide<TangentialLaw::Paper, FrictionCap::Contact>(c, overlap, 0.0, u, last, bond);
  EXPECT_EQ(o.ft, 0.0);
  // long enough: the cap
  for (int k = 0; k < 1000 && c.kt * u < 2 * cap; ++k)
    o = slide<TangentialLaw::Paper, FrictionCap::Contact>(c, overlap, v, u, last, bond);
  EXPECT_NEAR(o.ft, cap, 1e-12 * cap);  // (the overlap is d - 2r in doubles)
  // the heat of a step is the midpoint work of the force over its slip
  const double before = last[0];
  o = slide<TangentialLaw::Paper, FrictionCap::Contact>(c, overlap, -v, u, last, bond);
  EXPECT_DOUBLE_EQ(o.dissipated, 0.5 * (before + o.ft) * (-v) * c.dt);
  // apart: reset, and the last step's force does its half of the work
  const double r = 0.5;
  const double before2 = last[0];
  o = pair_law<TangentialLaw::Paper, FrictionCap::Contact>(c, 2 * r + 1e-3, 0.0, 0.0, v, 0.0, 0.0, r, r, 0.0, 0.0, u,
                                                           last, bond);
  EXPECT_EQ(u, 0.0);
  EXPECT_EQ(last[0], 0.0);
  EXPECT_EQ(last[1], 0.0);
  EXPECT_DOUBLE_EQ(o.dissipated, 0.5 * before2 * v * c.dt);
}

TEST(FrictionCap, ThePulledBondedPairSlidesAtTheNetCapBelowTheContactCap) {
  // a bonded pair held in contact by its bond's pull C: the contact pushes back with kn delta = C + load
  const double C = 6.4e5;  // Bo = 50
  const ContactConstants c = paper_constants(C);
  const double load = 2e5, overlap = (C + load) / c.kn, fn = c.kn * overlap;
  const double v = 0.5;  // sliding: the trial spring far beyond either cap
  for (const bool net : {false, true}) {
    double xi = 1.0, last[2] = {0, 0};
    uint8_t bond = 1;
    const PairOutcome o = net ? slide<TangentialLaw::Spring, FrictionCap::Net>(c, overlap, v, xi, last, bond)
                              : slide<TangentialLaw::Spring, FrictionCap::Contact>(c, overlap, v, xi, last, bond);
    EXPECT_EQ(bond, 1);
    EXPECT_NEAR(o.ft, net ? c.mu * (fn - C) : c.mu * fn, 1e-12 * c.mu * fn) << (net ? "net" : "contact");
  }
  // an unbonded pair: the two caps are the same
  double xi = 1.0, xi2 = 1.0, last[2] = {0, 0};
  uint8_t b0 = 0, b1 = 0;
  const double f_contact = slide<TangentialLaw::Spring, FrictionCap::Contact>(c, overlap, v, xi, last, b0).ft;
  const double f_net = slide<TangentialLaw::Spring, FrictionCap::Net>(c, overlap, v, xi2, last, b1).ft;
  EXPECT_EQ(f_contact, f_net);
  // and the net cap is never negative: a pair pulled into a shallower overlap than C/kn slides freely
  double xi3 = 1.0;
  uint8_t b2 = 1;
  const PairOutcome shallow = slide<TangentialLaw::Spring, FrictionCap::Net>(c, 0.5 * C / c.kn, v, xi3, last, b2);
  EXPECT_EQ(shallow.ft, 0.0);
}

namespace {

// A grain of radius R0 wedged in the groove of two touching fixed spheres of radius R0, its rotation
// locked, the groove tilted by `tilt_deg` (its contact normals point from the grain at -90 + tilt -/+ 30
// degrees): past 30 degrees gravity leans out of the groove, and friction holds the grain in it (the
// issue's one-grain check, which tilted gravity by 31-55 degrees instead).
Simulation groove(int64_t law, double dt_factor, double tilt_deg = 40.0, double half_deg = 30.0) {
  Params prm;
  prm.tangential_law = law;
  prm.dt_factor = dt_factor;
  Simulation s(prm);
  const double R = prm.radius;
  const double d = 2 * R - prm.m0() * prm.gravity / prm.kn;  // about the static overlap
  for (const double side : {-half_deg, half_deg}) {
    const double a = (-90.0 + tilt_deg + side) * kPi / 180.0;
    s.particles_mut().add(d * std::cos(a), d * std::sin(a), R, prm.density, Kind::Floor);
  }
  s.particles_mut().add(0.0, 0.0, R, prm.density, Kind::Mobile);
  s.particles_mut().inv_inertia.back() = 0.0;  // rotation locked
  s.begin_free_run();
  return s;
}

struct Drift {
  double speed = 0;       // of the grain's mean position between the two windows [m/s]
  double budget = 0;      // |change of the total energy| over the drift's time [J]
  double dissipated = 0;  // heat over the drift's time [J]
};

// The grain's mean position over [t0, t0 + w] and [t1, t1 + w] (averaging out the contacts' ringing),
// and the drift between the two.
Drift drift_of(Simulation s, double t0 = 0.2, double t1 = 1.2, double w = 0.2) {
  const uint64_t every = 10;
  auto mean_over = [&](double from, double to) {
    while (s.time() < from) s.step(every);
    double x = 0, z = 0;
    int n = 0;
    while (s.time() < to) {
      s.step(every);
      const int k = slot_of(s, 2);
      x += s.particles().x[k], z += s.particles().z[k], ++n;
    }
    return std::pair<double, double>{x / n, z / n};
  };
  Drift r;
  const auto [x0, z0] = mean_over(t0, t0 + w);
  const Energy e0 = s.energy();
  const auto [x1, z1] = mean_over(t1, t1 + w);
  const Energy e1 = s.energy();
  r.speed = std::hypot(x1 - x0, z1 - z0) / (t1 - t0);
  r.budget = std::fabs(e1.total() - e0.total());
  r.dissipated = e1.dissipated - e0.dissipated;
  return r;
}

}  // namespace

TEST(PaperLaw, AGrainInATiltedGrooveCreepsAtASpeedProportionalToDtAndNotAtAllUnderTheSpring) {
  const Drift paper = drift_of(groove(kPaperLaw, 0.01)), paper_half = drift_of(groove(kPaperLaw, 0.005));
  const Drift spring = drift_of(groove(kSpringLaw, 0.01));
  const Params prm;
  // the one-grain check: v = c mu (F_n / m) dt with c = 0.025-0.6 (F_n / m below g)
  const double scale = prm.friction * prm.gravity * prm.dt();
  EXPECT_GT(paper.speed, 0.02 * scale);
  EXPECT_LT(paper.speed, 1.0 * scale);
  EXPECT_NEAR(paper.speed / paper_half.speed, 2.0, 0.1) << paper.speed << " " << paper_half.speed;
  EXPECT_LT(spring.speed, 1e-3 * paper.speed) << spring.speed;
  // the creep turns potential energy into heat, all of it counted
  EXPECT_GT(paper.dissipated, 0.0);
  EXPECT_LT(paper.budget, 1e-3 * paper.dissipated) << paper.budget << " of " << paper.dissipated;
}

TEST(PaperLaw, AGrainChatteringInPlaceCountsNoHeat) {
  // In a wider groove (normals at -/+ 45 degrees, tilted 25) the grain does not creep: its friction flips
  // with its slip every step and it zig-zags in place by dt^2 a. Nothing is lost, so no heat may be counted;
  // the dashpot's heat as gamma vn^2 dt of the predicted speed counted 4e-3 J a second here.
  const Drift d = drift_of(groove(kPaperLaw, 0.01, 25.0, 45.0));
  EXPECT_LT(d.speed, 1e-12);
  EXPECT_LT(std::fabs(d.dissipated), 1e-9) << d.dissipated;
  EXPECT_LT(d.budget, 1e-9) << d.budget;
}

TEST(PaperLaw, TheEnergyBudgetClosesForASlidingGrain) {
  // a grain sliding on a flat floor (a sphere too large to be curved here) until it stops and rolls
  Params prm;
  prm.tangential_law = kPaperLaw;
  Simulation s(prm);
  const double big = 1e4, R = prm.radius;
  s.particles_mut().add(0.0, -big, big, prm.density, Kind::Floor);
  s.particles_mut().add(0.0, R - prm.m0() * prm.gravity / prm.kn, R, prm.density, Kind::Mobile);
  s.particles_mut().vx[1] = 1.0;
  s.begin_free_run();
  const double e0 = s.energy().total(), k0 = s.energy().kinetic;
  s.step(20000);  // sliding lasts 2 v0 / (7 mu g) = 0.049 s = 4200 steps
  const Energy e = s.energy();
  EXPECT_GT(e.dissipated, 0.2 * k0);  // it slid: friction took a share of the kinetic energy
  EXPECT_LT(std::fabs(e.total() - e0), 1e-4 * e.dissipated) << e.total() - e0 << " of " << e.dissipated;
}

namespace {

// A small settled column (shared through copies), released under each variant.
const Simulation& settled() {
  static Simulation s = [] {
    Params p;
    p.particles = 120;
    p.a = 1.5;
    p.bo = 1;
    p.dt_factor = 0.03;
    Simulation sim(p, 1);
    sim.build_column();
    if (sim.settle({}) != Outcome::AtRest) throw std::runtime_error("settle failed: " + sim.failure());
    return sim;
  }();
  return s;
}

Simulation released_as(int64_t law, int64_t cap, int threads) {
  Simulation s = settled();
  Params p = s.params();
  p.tangential_law = law, p.friction_cap = cap;
  s.adopt_params(p);
  s.set_threads(threads);
  s.release();
  return s;
}

}  // namespace

TEST(Models, EveryVariantGivesTheSameBitsOnOneAndTwoThreadsAndAcrossACheckpoint) {
  constexpr uint64_t kSteps = 6000;
  for (const int64_t law : {kSpringLaw, kPaperLaw})
    for (const int64_t cap : {kCapContact, kCapNet}) {
      SCOPED_TRACE("law " + std::to_string(law) + " cap " + std::to_string(cap));
      Simulation one = released_as(law, cap, 1), two = released_as(law, cap, 2);
      one.step(kSteps);
      two.step(kSteps);
      expect_same_state(one, two);
      EXPECT_TRUE(same_bits(one.pairs().last_force(), two.pairs().last_force()));
      EXPECT_EQ(one.pairs().last_force().empty(), law == kSpringLaw);

      Simulation part = released_as(law, cap, 1);
      part.step(kSteps / 3);
      std::stringstream ckpt;
      part.save(ckpt);
      Simulation resumed = Simulation::load(ckpt, 2);
      resumed.step(kSteps - kSteps / 3);
      expect_same_state(one, resumed);
      EXPECT_TRUE(same_bits(one.pairs().last_force(), resumed.pairs().last_force()));
    }
  // and the variants are different models: their states part
  Simulation spring = released_as(kSpringLaw, kCapContact, 1), paper = released_as(kPaperLaw, kCapContact, 1);
  spring.step(kSteps), paper.step(kSteps);
  EXPECT_FALSE(same_bits(spring.particles().x, paper.particles().x));
}

TEST(ReleaseAfterRest, TheBondedColumnWaitsInItsWallsUntilTheFirstCheckAtRest) {
  Simulation s = settled();
  Params p = s.params();
  p.release = kReleaseAfterRest;
  p.bo = 5;  // the bonds pull the settled grains together: the column moves before it rests again
  s.adopt_params(p);
  s.release();
  ASSERT_EQ(s.phase(), Phase::Resting);
  const std::size_t with_wall = s.particles().size();
  const double tau = s.column().tau_ff;
  const uint64_t every = std::max<uint64_t>(1, uint64_t(std::llround(StopRule::kCheckTff * tau / p.dt())));
  // pause at every check; keep the last state seen still resting inside the walls
  RunControl pause;
  pause.tick_steps = every;
  pause.on_tick = [](const Simulation&) { return false; };
  Simulation last = s;
  int checks = 0;
  while (s.phase() == Phase::Resting) {
    last = s;
    ASSERT_EQ(s.collapse(pause), Outcome::Paused);
    ++checks;
  }
  EXPECT_GT(checks, 1);
  const double v_rest = p.settle_rest_velocity * std::sqrt(p.gravity * p.radius);
  auto rms = [](const Simulation& q) {
    double s2 = 0;
    int n = 0;
    for (std::size_t k = 0; k < q.particles().size(); ++k)
      if (q.particles().mobile(k)) s2 += std::pow(q.particles().vx[k], 2) + std::pow(q.particles().vz[k], 2), ++n;
    return std::sqrt(s2 / n);
  };
  // every check while resting failed the criterion ...
  EXPECT_TRUE(last.time() < tau || rms(last) >= v_rest) << last.time() << " " << rms(last);
  // ... and the next one, where the wait ended, meets it: the state the wall was removed from
  last.step(every);
  EXPECT_GE(last.time(), tau);
  EXPECT_LT(rms(last), v_rest);
  // the wall is gone, the bonds were made once, inside the walls, and the collapse starts at t = 0
  EXPECT_EQ(s.phase(), Phase::Collapsing);
  EXPECT_LT(s.particles().size(), with_wall);
  EXPECT_GT(s.bonds_made(), 0);
  EXPECT_LE(s.time(), every * p.dt() * 1.0000001);
}

TEST(ReleaseAfterRest, ACheckpointWhileRestingResumesBitwise) {
  Params p = settled().params();
  p.release = kReleaseAfterRest;
  p.friction_cap = kCapNet;
  p.bo = 5;
  p.max_tff = 2;  // a short collapse after the rest: this test is about the bits through the phases
  Simulation whole = settled(), part = settled();
  whole.adopt_params(p), part.adopt_params(p);
  whole.release(), part.release();
  const Outcome o = whole.collapse({});
  EXPECT_EQ(o, Outcome::MaxTime) << whole.failure();  // it came to rest in its walls, and collapsed to max_tff
  int restores = 0;
  const Outcome q = run_through_checkpoints(part, 5000, /*alternate_threads=*/true, restores);
  EXPECT_GT(restores, 2);
  EXPECT_EQ(q, o);
  expect_same_state(whole, part);
  EXPECT_TRUE(same_bits(whole.pairs().last_force(), part.pairs().last_force()));
}
