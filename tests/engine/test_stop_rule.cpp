// The stop rule (engine/stop_rule.hpp, docs/stop_rule.md) at each of its edges: a ringing deposit ends
// within its tolerance; a column that fails after a static period longer than every quiet window is not
// ended before it fails; a column that stands is `stable`, one that collapses is not; the rule's state
// survives a checkpoint; checkpoints of the old rule are refused with a message, settled columns load.
// The first tests drive the rule alone with check sequences built by hand, so that what happens at each
// time is known exactly; the others run small real columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>

#include "engine/binary_io.hpp"
#include "engine/simulation.hpp"
#include "engine/stop_rule.hpp"
#include "scene.hpp"

using namespace talus;

namespace {

constexpr double kTau = 2.0, kL0 = 30.0, kH0 = 80.0;  // a made-up column [s, m, m]

Params rule_params() {
  Params p;  // the defaults: quiet 3, settle window 5, stand window 40 tau_ff
  return p;
}

// The check at time t [tau_ff] of a scene given by `at(t)`; the checks come every kCheckTff tau_ff.
using Scene = std::function<StopRule::Check(double t_tff)>;

struct Ending {
  StopReason why = StopReason::None;
  double t_tff = 0;
  StopRule::Check last;
};

Ending run_rule(StopRule& rule, const Scene& at, double until_tff, double from_tff = 0) {
  const int n0 = int(std::llround(from_tff / StopRule::kCheckTff)), n1 = int(std::llround(until_tff / StopRule::kCheckTff));
  for (int k = n0 + 1; k <= n1; ++k) {
    const double t = k * StopRule::kCheckTff;
    StopRule::Check c = at(t);
    c.t = t * kTau;
    const StopReason why = rule.check(c);
    if (why != StopReason::None) return {why, t, c};
  }
  return {StopReason::None, until_tff, at(until_tff)};
}

// A brittle deposit: flows until 10 tau_ff, then rings for ever: its rms speed stays far above rest, the
// front and height flicker by 0.4 of their tolerance, a bond breaks every 2 tau_ff and takes one grain
// off (one fragment more out of ~500: within the 1 % tolerance).
StopRule::Check ringing_deposit(double t) {
  StopRule::Check c;
  const double s = std::min(t, 10.0) / 10.0;  // the flow's progress
  const double flicker = std::sin(37.0 * t);
  c.rms = t < 10 ? 5.0 : 0.5;  // rest is 0.01 sqrt(g R0) = 0.022 m/s
  c.broken = int64_t(200 * s) + (t > 10 ? int64_t((t - 10) / 2) : 0);
  c.m.front = kL0 * (1 + 2.4 * s) + 0.4 * 0.02 * kL0 * flicker;
  c.m.height = kH0 * (1 - 0.7 * s) + 0.4 * 0.01 * kH0 * flicker;
  c.m.phi = 0.3 * s + 0.0001 * c.broken;
  c.m.displaced = 0.6 * s;
  c.m.fragments = 400 + c.broken / 2;
  return c;
}

// A column that stands still from 0.5 tau_ff on (corner grains fell at release: 0.3 % of the volume
// displaced), at rest by the rms speed, no bond breaking, and then fails at t_fail: the front runs out,
// bonds break, and the deposit comes to rest 8 tau_ff later.
Scene static_then_fail(double t_fail) {
  return [t_fail](double t) {
    StopRule::Check c;
    c.m.phi = 1.0;  // the corner grains are fine
    c.m.fragments = 10;
    c.m.displaced = 0.003;
    c.m.front = kL0 + 0.5;
    c.m.height = kH0;
    c.broken = t < 0.5 ? 3 : 4;  // the last bond of the release breaks at 0.5 tau_ff
    c.rms = t < 0.5 ? 1.0 : 0.001;
    if (t > t_fail) {
      const double s = std::min(1.0, (t - t_fail) / 8.0);
      c.rms = s < 1 ? 3.0 : 0.001;
      c.m.front = kL0 + 0.5 + 40.0 * s;
      c.m.height = kH0 * (1 - 0.5 * s);
      c.m.displaced = 0.003 + 0.5 * s;
      c.broken = 4 + int64_t(300 * s);
      c.m.fragments = 10 + c.broken;
      c.m.phi = 0.2 + 0.1 * s;
    }
    return c;
  };
}

}  // namespace

TEST(StopRule, ARingingDepositEndsBySettledWithinItsTolerance) {
  StopRule rule(rule_params(), kTau, kL0, kH0);
  const Ending e = run_rule(rule, ringing_deposit, 400);
  ASSERT_EQ(e.why, StopReason::Settled) << stop_reason_name(e.why);
  // the outcome stopped changing beyond its tolerances at 10 tau_ff: one settle window (5) later it ends
  EXPECT_NEAR(e.t_tff, 15.0, 0.06);
  EXPECT_TRUE(rule.collapsed());
  // ... with the outcome within its tolerances of what it is long after
  const StopRule::Check late = ringing_deposit(400);
  EXPECT_LE(std::abs(e.last.m.front - late.m.front), 0.02 * kL0);
  EXPECT_LE(std::abs(e.last.m.phi - late.m.phi), 0.02);  // Phi creeps 1e-4 a broken bond
}

TEST(StopRule, AColumnThatFailsAfterAStaticPeriodIsNotEndedBeforeItFails) {
  // static from 0.5 to 35 tau_ff: far longer than quiet_tff (3) and the settle window (5), and at rest by
  // the rms speed all along; shorter than the stand window (40)
  StopRule rule(rule_params(), kTau, kL0, kH0);
  const Ending e = run_rule(rule, static_then_fail(35.0), 400);
  ASSERT_EQ(e.why, StopReason::Rest) << stop_reason_name(e.why);  // the deposit at rest ends it
  EXPECT_GT(e.t_tff, 35.0 + 8.0);                                    // after it failed and came to rest
  EXPECT_NEAR(e.t_tff, 35.0 + 8.0 + 3.0, 0.11);                      // ... quiet_tff after
  EXPECT_TRUE(rule.collapsed());
}

// A column whose free corner creeps, with no bond breaking and its front, height and fragments within
// their tolerances (the corner drifts 0.4 R0 over the stand window's second half, the front 0.3 of its
// tolerance), until it fails at t_fail (docs/stop_rule.md, "Creep").
Scene creeping_then_fail(double t_fail, double creep_m_per_tff) {
  return [=](double t) {
    StopRule::Check c = static_then_fail(t_fail)(t);
    for (int k = 0; k < StopRule::kCornerGrains; ++k)
      c.cx[k] = kL0 - 0.5 * k + creep_m_per_tff * t, c.cz[k] = kH0 - 0.5 * k - 0.5 * creep_m_per_tff * t;
    if (t <= t_fail) c.m.front += 0.3 * 0.02 * kL0 * t / t_fail;
    return c;
  };
}

// The creep measure is read under the law that creeps (tangential_law: paper); under the spring it is not.
Params creep_params() {
  Params p = rule_params();
  p.tangential_law = kPaperLaw;
  return p;
}

TEST(StopRule, UnderTheSpringACreepingCornerDoesNotDelayStanding) {
  StopRule rule(rule_params(), kTau, kL0, kH0);
  rule.set_corner({0, 1, 2, 3, 4, 5, 6});
  const Ending e = run_rule(rule, creeping_then_fail(1e9, 0.01), 400);
  EXPECT_EQ(e.why, StopReason::Standing) << stop_reason_name(e.why) << " at " << e.t_tff;
  EXPECT_NEAR(e.t_tff, 40.5, 0.06);
}

TEST(StopRule, AColumnWhoseCornerCreepsIsNotStandingAndFailsLater) {
  StopRule rule(creep_params(), kTau, kL0, kH0);
  rule.set_corner({0, 1, 2, 3, 4, 5, 6});
  const Ending e = run_rule(rule, creeping_then_fail(60.0, 0.01), 400);
  ASSERT_EQ(e.why, StopReason::Rest) << stop_reason_name(e.why) << " at " << e.t_tff;
  EXPECT_NEAR(e.t_tff, 60.0 + 8.0 + 3.0, 0.11);  // it failed, came to rest, and was quiet for quiet_tff
  EXPECT_TRUE(rule.collapsed());
  // the same corner within tol_creep (1e-3 R0 over the window's second half): the column stands
  StopRule still(creep_params(), kTau, kL0, kH0);
  still.set_corner({0, 1, 2, 3, 4, 5, 6});
  const Ending s = run_rule(still, creeping_then_fail(1e9, 1e-6), 400);
  EXPECT_EQ(s.why, StopReason::Standing) << stop_reason_name(s.why);
  EXPECT_NEAR(s.t_tff, 40.5, 0.06);
  // and the measure is the median of the corner grains: one grain that moves (a pendulum, a grain that
  // drops) does not keep a column from standing
  StopRule one(creep_params(), kTau, kL0, kH0);
  one.set_corner({0, 1, 2, 3, 4, 5, 6});
  const Scene swinging = [](double t) {
    StopRule::Check c = creeping_then_fail(1e9, 0.0)(t);
    c.cx[3] += 0.3 * std::sin(3.0 * t);
    return c;
  };
  EXPECT_EQ(run_rule(one, swinging, 400).why, StopReason::Standing);
}

TEST(StopRule, AColumnThatStandsLongerThanTheStandWindowEndsStanding) {
  StopRule rule(rule_params(), kTau, kL0, kH0);
  const Ending e = run_rule(rule, static_then_fail(1e9), 400);
  ASSERT_EQ(e.why, StopReason::Standing) << stop_reason_name(e.why);
  EXPECT_NEAR(e.t_tff, 40.5, 0.06);  // the last bond broke at 0.5 tau_ff: a stand window later
  EXPECT_FALSE(rule.collapsed());
}

TEST(StopRule, ABrokenBondRestartsTheStandWindow) {
  StopRule rule(rule_params(), kTau, kL0, kH0);
  const Scene creaking = [](double t) {
    StopRule::Check c = static_then_fail(1e9)(t);
    c.broken += t > 30 ? 1 : 0;  // one bond more at 30 tau_ff, nothing else changes
    return c;
  };
  const Ending e = run_rule(rule, creaking, 400);
  ASSERT_EQ(e.why, StopReason::Standing);
  EXPECT_NEAR(e.t_tff, 70.0, 0.06);
}

TEST(StopRule, MaxTimeEndsARunThatNeverSettles) {
  Params p = rule_params();
  p.max_tff = 50;
  StopRule rule(p, kTau, kL0, kH0);
  const Scene flowing = [](double t) {
    StopRule::Check c = ringing_deposit(5);
    c.rms = 5;
    c.m.front = kL0 * (1 + 0.1 * t);
    return c;
  };
  const Ending e = run_rule(rule, flowing, 400);
  ASSERT_EQ(e.why, StopReason::MaxTime);
  EXPECT_NEAR(e.t_tff, 50.05, 0.06);
}

TEST(StopRule, AColumnStandingAtMaxTimeEndsStandingNotFailed) {
  Params p = rule_params();
  p.max_tff = 20;  // below the stand window (40)
  StopRule rule(p, kTau, kL0, kH0);
  const Ending e = run_rule(rule, static_then_fail(1e9), 400);
  ASSERT_EQ(e.why, StopReason::Standing) << stop_reason_name(e.why);
  EXPECT_NEAR(e.t_tff, 20.05, 0.06);
  EXPECT_FALSE(rule.collapsed());
}

TEST(StopRule, AHoldRunEndsAtHoldAndLogsWhenEachRuleFired) {
  Params p = rule_params();
  p.hold_tff = 100;
  StopRule rule(p, kTau, kL0, kH0);
  const Ending e = run_rule(rule, static_then_fail(35.0), 400);
  ASSERT_EQ(e.why, StopReason::Hold);
  EXPECT_NEAR(e.t_tff, 100.0, 0.06);
  // rest at 46 (quiet_tff after the last bond broke at 43); settled at ~48 (the settle window after the
  // fragments came within their tolerance at ~42.95); the stand window never held (the column failed at
  // 35, before 40.5)
  const std::string log = rule.log();
  double rest = 0, settled = 0;
  ASSERT_EQ(std::sscanf(log.c_str(), "rest=%lf;settled=%lf", &rest, &settled), 2) << log;
  EXPECT_NEAR(rest, 46.0, 0.06);
  EXPECT_NEAR(settled, 47.95, 0.06);
  EXPECT_EQ(log.find("standing"), std::string::npos) << log;
}

TEST(StopRule, ItsStateSurvivesASaveAndLoad) {
  StopRule whole(rule_params(), kTau, kL0, kH0);
  const Ending e = run_rule(whole, static_then_fail(35.0), 400);
  StopRule first(rule_params(), kTau, kL0, kH0);
  ASSERT_EQ(run_rule(first, static_then_fail(35.0), 30.0).why, StopReason::None);
  std::stringstream bytes;
  first.save(bytes);
  StopRule resumed;
  resumed.load(bytes);
  const Ending r = run_rule(resumed, static_then_fail(35.0), 400, 30.0);
  EXPECT_EQ(r.why, e.why);
  EXPECT_EQ(r.t_tff, e.t_tff);
  std::stringstream cut(bytes.str().substr(0, 40));
  StopRule broken;
  EXPECT_THROW(broken.load(cut), std::runtime_error);
}

// --- real columns --------------------------------------------------------------------------------

namespace {
Params small_column(double bo) {
  Params p;
  p.particles = 100;
  p.a = 1.0;
  p.bo = bo;
  p.dt_factor = 0.03;
  p.stand_window_tff = 6;  // a short stand window keeps the test short; the rule is the same
  return p;
}
}  // namespace

TEST(StopRule, AStandingColumnIsStableAndACollapsingOneIsNot) {
  Simulation strong(small_column(100), 1);
  ASSERT_EQ(strong.run(), Outcome::Stable) << strong.failure();
  EXPECT_STREQ(strong.ended_by(), "standing");
  EXPECT_FALSE(strong.stop_rule().collapsed());
  const double tau = strong.column().tau_ff;
  EXPECT_GE(strong.time(), 6.0 * tau);
  EXPECT_LT(strong.time(), 8.0 * tau);

  Simulation granular(small_column(0), 1);
  ASSERT_EQ(granular.run(), Outcome::AtRest) << granular.failure();
  EXPECT_TRUE(granular.stop_rule().collapsed());
  const std::string by = granular.ended_by();
  EXPECT_TRUE(by == "rest" || by == "settled") << by;
}

TEST(StopRule, TheRuleSurvivesACheckpointBitwise) {
  Simulation whole(small_column(100), 1);
  ASSERT_FALSE(outcome_is_failure(whole.run())) << whole.failure();
  Simulation part(small_column(100), 1);
  int restores = 0;
  // (one thread: tests/engine/test_determinism.cpp checks the same bits on 1 and 2 threads)
  const Outcome q = talus::test::run_through_checkpoints(part, 20000, /*alternate_threads=*/false, restores);
  EXPECT_EQ(q, whole.outcome());
  EXPECT_GT(restores, 3);
  EXPECT_EQ(part.steps(), whole.steps());
  EXPECT_STREQ(part.ended_by(), whole.ended_by());
  talus::test::expect_same_state(part, whole);
}

// A collapse checkpointed by engine revision 4 or older (its stop rule's STANDWIN section follows the run
// state) is refused with a message that says what changed; a settled column of those revisions loads.
TEST(StopRule, AnOldRevisionsCollapseCheckpointIsRefusedAndItsSettledColumnLoads) {
  Simulation s(small_column(30), 1);
  s.build_column();
  ASSERT_EQ(s.settle({}), Outcome::AtRest);
  std::stringstream settled;
  s.save(settled);
  s.release();
  s.step(100);
  std::stringstream now;
  s.save(now);
  // the old layout: after the run state, STANDWIN (t, bonds broken, x by id, z by id), REVISION 4
  std::ostringstream old_tail;
  bin::put_tag(old_tail, "STANDWIN");
  bin::put(old_tail, 0.0), bin::put(old_tail, int64_t(0));
  bin::put(old_tail, std::vector<double>(3, 0.0)), bin::put(old_tail, std::vector<double>(3, 0.0));
  bin::put_tag(old_tail, "REVISION");
  bin::put(old_tail, int32_t(4));
  bin::put_tag(old_tail, "ENDCKPT.");
  auto as_old = [&](const std::string& bytes) {
    const std::size_t at = bytes.rfind("REVISION");
    return bytes.substr(0, at) + old_tail.str();
  };
  std::stringstream old_collapse(as_old(now.str()));
  try {
    Simulation::load(old_collapse, 1);
    FAIL() << "an old revision's collapse checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("revision 4 or older"), std::string::npos) << e.what();
  }
  std::stringstream old_settled(as_old(settled.str()));
  Simulation back = Simulation::load(old_settled, 1);
  EXPECT_EQ(back.phase(), Phase::Settled);
  back.release();
  EXPECT_EQ(back.engine_revision(), kEngineRevision);
}

// --- A grain hanging from one bond ---------------------------------------------------------------
// A grain hanging from a single bond swings on it for ever: the bond holds the contact closed, so the
// normal dashpot sees no normal speed, and the grain rolls without slipping, so neither Coulomb
// sliding nor anything else in the law takes energy out (a deposit of the N = 10 000, Bo = 30
// convergence run holds one: docs/stability.md). It swings by more than R0/2, which is why the stop rule
// reads the outcome (front, height, Phi, fragments), not the grains' positions.

namespace {

// A grain of radius R hanging from a bond below a pivot grain of the same radius, held still by an
// infinite mass (a mobile grain, so that the bond forms), let go from rest at angle theta0. With
// `throw_vz`, a third grain (id 2), 5 m to the side, is thrown straight up at that speed.
Simulation pendulum(const Params& p, double theta0, double throw_vz = 0) {
  Simulation s(p, 1);
  const double R = p.radius, L = 2 * R;  // touching: the bond's overlap C/kn is ~1e-5 R
  Particles& q = s.particles_mut();
  q.add(0.0, 0.0, R, p.density, Kind::Mobile);  // id 0: the pivot
  q.add(L * std::sin(theta0), -L * std::cos(theta0), R, p.density, Kind::Mobile);  // id 1
  q.inv_mass[0] = q.inv_inertia[0] = 0.0;
  if (throw_vz != 0) {
    q.add(5.0, 0.0, R, p.density, Kind::Mobile);
    q.vz[2] = throw_vz;
  }
  s.begin_free_run();
  return s;
}

Params swinging() {
  Params p;
  p.bo = 30;  // the bond holds 30 times the grain's weight: it never breaks here
  p.dt_factor = 0.03;
  p.rest_velocity = 1e-12;  // the rms rule never ends it
  return p;
}

// Closed form: a sphere rolling without slipping around a fixed sphere, its centre at distance L from
// the pivot's, has kinetic energy (1/2)(1 + 2/5) m L^2 theta'^2, so T0 = 2 pi sqrt(7 L / (5 g)); at
// amplitude theta0, T = T0 (1 + theta0^2 / 16 + 11 theta0^4 / 3072 + ...).
double rolling_period(const Params& p, double theta0) {
  const double L = 2 * p.radius, t2 = theta0 * theta0;
  return 2 * M_PI * std::sqrt(7 * L / (5 * p.gravity)) * (1 + t2 / 16 + 11 * t2 * t2 / 3072);
}

}  // namespace

TEST(RollingPendulum, AGrainHangingFromOneBondSwingsUndampedAtTheRollingPendulumPeriod) {
  const Params p = swinging();
  const double theta0 = 0.3, want = rolling_period(p, theta0);
  Simulation s = pendulum(p, theta0);
  const double e0 = s.energy().total(), swing = s.particles().mass[0] * p.gravity * 2 * p.radius * (1 - std::cos(theta0));
  std::vector<double> ups;  // times the bob crosses below the pivot moving right (x from - to +)
  double x_prev = std::sin(theta0), t_prev = 0;
  double x_max_late = 0;
  const uint64_t chunk = 50;
  while (ups.size() < 7) {
    s.step(chunk);
    const int b = talus::test::slot_of(s, 1);
    const double x = s.particles().x[b], t = s.time();
    if (x_prev < 0 && x >= 0) ups.push_back(t_prev + (t - t_prev) * (-x_prev) / (x - x_prev));
    if (ups.size() >= 5) x_max_late = std::max(x_max_late, x);
    x_prev = x, t_prev = t;
    ASSERT_LT(t, 20 * want) << "the grain stopped swinging";
  }
  const double period = (ups.back() - ups.front()) / double(ups.size() - 1);
  std::printf("rolling pendulum at %.2f rad: period %.6f s, closed form %.6f s (%+.4f %%); amplitude %.6f of %.6f m\n",
              theta0, period, want, 100 * (period / want - 1), x_max_late, 2 * p.radius * std::sin(theta0));
  // measured 0.002 % from it; a disc's inertia (1/2 m R^2) would be 3.5 % off, a grain that slid 15 %
  EXPECT_NEAR(period, want, 2e-4 * want);
  // undamped: after five swings the amplitude is the one it started with, and the energy is conserved
  EXPECT_NEAR(x_max_late, 2 * p.radius * std::sin(theta0), 1e-3 * 2 * p.radius * std::sin(theta0));
  EXPECT_LT(std::abs(s.energy().total() - e0), 1e-3 * swing);
  EXPECT_EQ(s.bonds_intact(), 1);
}

