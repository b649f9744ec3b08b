// The standing rule (engine/simulation.cpp, docs/stability.md): a column that stands but rings, its
// rms speed never below rest_velocity, ends once a window of 10 quiet_tff passes with no bond broken
// and no grain moved R0/2; a collapse that is still flowing is never cut short by it; and the window
// survives a checkpoint, so that a resumed run ends where an uninterrupted one does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "engine/binary_io.hpp"
#include "engine/simulation.hpp"
#include "scene.hpp"

using namespace talus;

namespace {

// Small and coarse; rest_velocity so low that the rms rule can never end the run, as in a column
// whose undamped modes keep it ringing.
Params ringing(double bo) {
  Params p;
  p.particles = 120;
  p.a = 1.5;
  p.bo = bo;
  p.dt_factor = 0.03;
  p.quiet_tff = 0.5;  // window 5 tau_ff
  p.rest_velocity = 1e-12;
  p.max_tff = 200;
  return p;
}

double front(const Simulation& s) {
  double f = 0;
  const Particles& q = s.particles();
  for (std::size_t k = 0; k < q.size(); ++k)
    if (q.mobile(k)) f = std::max(f, q.x[k] + q.radius[k]);
  return f;
}

}  // namespace

TEST(StopRule, AStandingColumnThatRingsEndsByTheStandingRule) {
  Simulation s(ringing(80), 1);
  const Outcome o = s.run();
  ASSERT_FALSE(outcome_is_failure(o)) << s.failure();
  EXPECT_TRUE(s.ended_standing_still());
  EXPECT_STREQ(s.ended_by(), "standing");  // what the store records
  const double tau = s.column().tau_ff;
  EXPECT_GE(s.time(), 5.0 * tau);    // one whole window at least
  EXPECT_LT(s.time(), 100.0 * tau);  // long before max_tff
  EXPECT_LT(front(s), 1.5 * s.column().L0) << "the column should stand";
}

TEST(StopRule, AFlowingCollapseIsNotCutShort) {
  Params by_rms = ringing(0);
  by_rms.rest_velocity = 1e-2;  // the default: ends by the rms rule
  Simulation a(by_rms, 1), b(ringing(0), 1);
  ASSERT_FALSE(outcome_is_failure(a.run())) << a.failure();
  ASSERT_FALSE(outcome_is_failure(b.run())) << b.failure();
  EXPECT_FALSE(a.ended_standing_still());
  EXPECT_TRUE(b.ended_standing_still());
  EXPECT_STREQ(a.ended_by(), "rest");
  EXPECT_STREQ(b.ended_by(), "standing");
  EXPECT_GE(b.time(), a.time()) << "the standing rule ended a collapse before it was at rest";
  // the same deposit: nothing moved half a radius over the last window
  EXPECT_NEAR(front(b), front(a), 0.5 * by_rms.radius);
}

TEST(StopRule, TheWindowSurvivesACheckpoint) {
  Simulation whole(ringing(80), 1);
  ASSERT_FALSE(outcome_is_failure(whole.run())) << whole.failure();

  Simulation part(ringing(80), 1);
  int restores = 0;
  const Outcome q = talus::test::run_through_checkpoints(part, 20000, /*alternate_threads=*/false, restores);
  EXPECT_EQ(q, whole.outcome());
  EXPECT_GT(restores, 3);
  EXPECT_TRUE(part.ended_standing_still());
  EXPECT_EQ(part.steps(), whole.steps());
  EXPECT_EQ(part.time(), whole.time());
}

// --- The standing rule's mean form (engine revision 3) ------------------------------------------
// A grain hanging from a single bond swings on it for ever: the bond holds the contact closed, so the
// normal dashpot sees no normal speed, and the grain rolls without slipping, so neither Coulomb
// sliding nor anything else in the law takes energy out (a deposit of the N = 10 000, Bo = 30
// convergence run holds one: docs/stability.md). It swings by more than R0/2, so the standing rule's
// end points rarely match; its mean position over a window of several swings stays put.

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

// The scene as a collapse, so that collapse() applies its stop rules: tau_ff is set to the period.
void as_collapse(Simulation& s, double tau) {
  Column& c = s.column_mut();
  c.tau_ff = tau, c.H0 = 2 * s.params().radius, c.L0 = 2 * s.params().radius, c.floor_end = 1e9;
}

// The stop-rule scenes below: a swing of 0.5 rad, tau_ff one period, windows of 5.5 swings (the grain is
// at opposite ends of its swing, 1 m apart, at every window's end points, so the end-point form can never
// end the run; the means of two windows agree).
constexpr double kTheta0 = 0.5;
Params swinging_in_windows() {
  Params p = swinging();
  p.quiet_tff = 0.55;
  p.max_tff = 60;
  return p;
}
double window_of(const Params& p) { return 10 * p.quiet_tff * rolling_period(p, kTheta0); }

Simulation swinging_collapse(const Params& p, double throw_vz = 0) {
  Simulation s = pendulum(p, kTheta0, throw_vz);
  as_collapse(s, rolling_period(p, kTheta0));
  return s;
}

}  // namespace

TEST(StopRule, AGrainHangingFromOneBondSwingsUndampedAtTheRollingPendulumPeriod) {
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

TEST(StopRule, ADepositWithASwingingGrainEndsByTheRuleOnAverage) {
  const Params p = swinging_in_windows();
  const double period = rolling_period(p, kTheta0);
  Simulation s = swinging_collapse(p);
  const Outcome o = s.collapse({});
  ASSERT_FALSE(outcome_is_failure(o)) << s.failure();
  EXPECT_FALSE(s.ended_standing_still());
  EXPECT_TRUE(s.ended_standing_on_average());
  EXPECT_STREQ(s.ended_by(), "standing_on_average");
  const double window = window_of(p);
  EXPECT_GE(s.time(), 2 * window);  // two whole windows: one to compare with
  EXPECT_LT(s.time(), 2 * window + 0.06 * period);  // ... and it ends at the second
  EXPECT_EQ(s.bonds_intact(), 1);
}

TEST(StopRule, AGrainThatDriftsIsNeverStillOnAverage) {
  Params p = swinging();
  p.gravity = 0;
  p.bo = 0;
  p.quiet_tff = 0.5;  // windows of 5 s
  p.max_tff = 20;
  Simulation s(p, 1);
  s.particles_mut().add(0.0, 0.0, p.radius, p.density, Kind::Mobile);
  s.particles_mut().vx[0] = 0.06;  // 0.3 m, more than R0/2, per window
  s.begin_free_run();
  as_collapse(s, 1.0);
  EXPECT_EQ(s.collapse({}), Outcome::MaxTime);
  EXPECT_STREQ(s.ended_by(), "");
}

// The sums go by permanent id, not by slot: neighbour-list rebuilds reorder the slots along the bins.
// Beside the pendulum, a grain thrown straight up 5 m away comes down past it in the middle of the second
// window (and is lost below the floor's level): the bins' rows shift with the lowest grain, so the slots
// of the pendulum's grains change then. Checkpoints every 60 000 steps; the run ends at the same step as
// uninterrupted, by the mean form. (One thread: the sums are serial code, and two threads on a scene of
// three grains cost a minute on a busy machine; Determinism.* covers the thread count.)
TEST(StopRule, TheMeanWindowSurvivesACheckpointAndAReorderOfTheSlots) {
  const Params p = swinging_in_windows();
  const double period = rolling_period(p, kTheta0), window = window_of(p);
  const double throw_vz = 0.5 * p.gravity * 1.5 * window;  // back down at 1.5 windows
  Simulation whole = swinging_collapse(p, throw_vz);
  const int pivot_slot = talus::test::slot_of(whole, 0);
  ASSERT_FALSE(outcome_is_failure(whole.collapse({}))) << whole.failure();
  EXPECT_TRUE(whole.ended_standing_on_average());
  EXPECT_GE(whole.time(), 2 * window);  // at the second window's end, as without the thrown grain
  EXPECT_LT(whole.time(), 2 * window + 0.06 * period);
  EXPECT_EQ(whole.lost(), 1);
  ASSERT_NE(talus::test::slot_of(whole, 0), pivot_slot) << "the slots were not reordered: the test tests nothing";

  Simulation part = swinging_collapse(p, throw_vz);
  int restores = 0;
  const Outcome o = talus::test::run_through_checkpoints(part, 60000, /*alternate_threads=*/false, restores);
  EXPECT_EQ(o, whole.outcome());
  EXPECT_GT(restores, 5);
  EXPECT_TRUE(part.ended_standing_on_average());
  EXPECT_EQ(part.steps(), whole.steps());
  EXPECT_EQ(part.time(), whole.time());
}

namespace {
// A checkpoint as an older engine wrote it (the sections from `tag` on removed); the tag must be there.
std::string without_sections_from(const std::string& bytes, const char* tag) {
  EXPECT_NE(bytes.rfind(tag), std::string::npos) << tag;
  return talus::test::without_sections_from(bytes, tag);
}

// The pendulum run paused three swings into its first window: the grain at the end of its swing, as when
// it was let go, so that the end-point form's end points differ by the swing's width in every window after.
std::string pendulum_checkpoint(const Params& p, double& t_saved) {
  Simulation part = swinging_collapse(p);
  part.step(static_cast<uint64_t>(3 * rolling_period(p, kTheta0) / p.dt()));
  t_saved = part.time();
  std::stringstream now;
  part.save(now);
  return now.str();
}
}  // namespace

// A checkpoint written before the mean form (engine revision 2 or older) holds no sums: the mean form's
// window starts when it is loaded, so the run ends two windows after it was resumed.
TEST(StopRule, ACheckpointWithoutTheMeansStartsTheirWindowWhenLoaded) {
  const Params p = swinging_in_windows();
  const double period = rolling_period(p, kTheta0), window = window_of(p);
  double t_saved = 0;
  std::stringstream old(without_sections_from(pendulum_checkpoint(p, t_saved), "MEANWIN2"));
  Simulation resumed = Simulation::load(old, 1);
  ASSERT_FALSE(outcome_is_failure(resumed.collapse({}))) << resumed.failure();
  EXPECT_TRUE(resumed.ended_standing_on_average());
  EXPECT_GE(resumed.time(), t_saved + 2 * window);
  EXPECT_LT(resumed.time(), t_saved + 2 * window + 0.06 * period);
}

// ... while the end-point form's window goes on as it was saved: a run that form ends (a standing column
// that rings) ends at the same step from an old checkpoint as uninterrupted.
TEST(StopRule, ACheckpointWithoutTheMeansKeepsTheEndPointWindow) {
  Simulation whole(ringing(80), 1);
  ASSERT_FALSE(outcome_is_failure(whole.run())) << whole.failure();
  ASSERT_TRUE(whole.ended_standing_still());

  Simulation part(ringing(80), 1);
  part.build_column();
  ASSERT_EQ(part.settle({}), Outcome::AtRest);
  part.release();
  RunControl pause;
  pause.tick_steps = whole.steps() / 2;  // mid-window: the window is 5 tau_ff, the run ends at 5-10
  pause.on_tick = [](const Simulation&) { return false; };
  ASSERT_EQ(part.collapse(pause), Outcome::Paused);
  std::stringstream now;
  part.save(now);
  std::stringstream old(without_sections_from(now.str(), "MEANWIN2"));
  Simulation resumed = Simulation::load(old, 1);
  ASSERT_FALSE(outcome_is_failure(resumed.run())) << resumed.failure();
  EXPECT_TRUE(resumed.ended_standing_still());
  EXPECT_EQ(resumed.steps(), whole.steps());
}

// The first layout of the means (written for an hour of session 6, by a binary that a campaign resumed
// from): its window was the end-point form's, and a flag said whether its sums covered all of it.
TEST(StopRule, TheFirstLayoutOfTheMeansIsRead) {
  const Params p = swinging_in_windows();
  const double period = rolling_period(p, kTheta0), window = window_of(p);
  Simulation whole = swinging_collapse(p);
  ASSERT_FALSE(outcome_is_failure(whole.collapse({}))) << whole.failure();

  double t_saved = 0;
  const std::string now = pendulum_checkpoint(p, t_saved);
  // MEANWIN2: mean_t, mean_broken, sums x, sums z, samples, last means x, z; MEANWIN.: the same without
  // the first two and with the flag after the samples
  const std::size_t at = now.rfind("MEANWIN2");
  ASSERT_NE(at, std::string::npos);
  std::istringstream in(now.substr(at + 8));
  double mean_t;
  int64_t mean_broken;
  std::vector<double> sx, sz, lx, lz;
  uint64_t samples;
  bin::get(in, mean_t), bin::get(in, mean_broken), bin::get(in, sx), bin::get(in, sz), bin::get(in, samples);
  bin::get(in, lx), bin::get(in, lz);
  EXPECT_EQ(mean_t, 0.0);  // a fresh run's windows start at release, together
  for (bool covered : {true, false}) {
    std::ostringstream first;
    bin::put_tag(first, "MEANWIN.");
    bin::put(first, sx), bin::put(first, sz), bin::put(first, samples), bin::put(first, covered);
    bin::put(first, lx), bin::put(first, lz);
    std::string bytes = without_sections_from(now, "MEANWIN2");
    bytes.insert(bytes.rfind("ENDCKPT."), first.str());
    std::stringstream old(bytes);
    Simulation resumed = Simulation::load(old, 1);
    ASSERT_FALSE(outcome_is_failure(resumed.collapse({}))) << resumed.failure();
    EXPECT_TRUE(resumed.ended_standing_on_average());
    if (covered) {
      EXPECT_EQ(resumed.steps(), whole.steps());
    } else {  // sums that did not cover their window: as without them
      EXPECT_GE(resumed.time(), t_saved + 2 * window);
      EXPECT_LT(resumed.time(), t_saved + 2 * window + 0.06 * period);
    }
  }
}
