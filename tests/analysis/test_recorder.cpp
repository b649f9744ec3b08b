// The recorder on engine runs: a hand-made free-fall scene with known answers (slots reordered by
// the engine, so the id mapping is exercised), a checkpoint/resume that must give a bitwise equal
// state, and a small full column collapse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "analysis/recorder.hpp"
#include "engine/simulation.hpp"

namespace talus {
namespace {

// Six grains (R = 0.5) falling freely from z = 100 m with no floor, far apart in x, so only the
// bonds act between them. Added in an order that is not the bin (x) order: the engine reorders the
// slots at once, so slot != id from release on.
//   id 0: x = 30,  vx = +20   a singleton, far ahead of the main mass, displaced
//   id 1: x = -30, vx = 0     a singleton that only falls: 2 m by the end, not displaced (limit 5 m)
//   id 2..4: x = 0, 1, 2, vx = +10, touching: bonded chain 2-3-4 (Bo = 10), the main mass, displaced
//   id 5: x = -60, vx = -10   a singleton, displaced
Simulation free_fall_scene() {
  Params prm;
  prm.bo = 10;
  Simulation s(prm);
  Particles& p = s.particles_mut();
  const double R = prm.radius;
  const double xs[6] = {30, -30, 0, 1, 2, -60}, vs[6] = {20, 0, 10, 10, 10, -10};
  for (int i = 0; i < 6; ++i) {
    p.add(xs[i], 100.0, R, prm.density, Kind::Mobile);
    p.vx[i] = vs[i];
  }
  s.begin_free_run();
  return s;
}

// Steps for a 2 m fall: t = sqrt(2 * 2 / g).
uint64_t two_metre_fall_steps(const Simulation& s) {
  return static_cast<uint64_t>(std::sqrt(4.0 / s.params().gravity) / s.params().dt());
}

TEST(Recorder, FreeFallSceneGivesTheHandComputedDeposit) {
  Simulation s = free_fall_scene();
  CollapseRecorder rec{AnalysisParams{}};
  s.add_observer(&rec);
  const uint64_t n = two_metre_fall_steps(s);
  s.step(n);
  // The engine did reorder: some slot holds another id.
  bool reordered = false;
  for (std::size_t k = 0; k < s.particles().size(); ++k) reordered = reordered || s.particles().id[k] != int32_t(k);
  EXPECT_TRUE(reordered);
  ASSERT_EQ(s.bonds_made(), 2);
  rec.finish(s, Outcome::AtRest);
  const RunResult r = rec.result();
  const double T = s.time();

  // Deposit, ordered by id.
  const Deposit& d = r.deposit;
  ASSERT_EQ(d.id, (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(d.displaced, (std::vector<uint8_t>{1, 0, 1, 1, 1, 1}));
  EXPECT_EQ(d.fragment_size, (std::vector<int32_t>{1, 1, 3, 3, 3, 1}));
  EXPECT_EQ(d.fragment, (std::vector<int32_t>{0, 1, 2, 2, 2, 3}));  // labels by smallest id
  EXPECT_EQ(d.main_mass, (std::vector<uint8_t>{0, 0, 1, 1, 1, 0}));
  for (double z0 : d.z0) EXPECT_EQ(z0, 100.0);
  EXPECT_NEAR(d.x[1], -30.0, 1e-12);
  EXPECT_NEAR(d.z[1], 100.0 - 2.0, 1e-3);

  // Front of the main mass (not the singleton ahead): x_4 + R = 2 + 10 T + 0.5, up to the bonds'
  // overlap (~1e-5 m).
  EXPECT_NEAR(r.L_inf, 2.5 + 10.0 * T, 1e-3);
  EXPECT_TRUE(std::isnan(r.eta));  // a hand-made scene has no column width L0
  EXPECT_NEAR(r.H_inf, 98.5, 1e-3);

  // Fragments {0}, {1}, {2,3,4}, {5}: 4, the largest 3, eps = 3 of 6 equal volumes.
  EXPECT_EQ(r.fragments, 4);
  EXPECT_EQ(r.largest_fragment, 3);
  EXPECT_DOUBLE_EQ(r.eps_inf, 0.5);
  EXPECT_EQ(r.bonds_broken, 0);

  // Grain sizes over the 5 displaced: two fine, three in a fragment of 3. N = 6.
  // F(1) = 2/5, F(3) = 1; A = 0.4 ln 3 + (ln 6 - ln 3); Phi = A / ln 6 = (0.439445 + 0.693147) / 1.791759 = 0.632112.
  EXPECT_EQ(r.grain.s, (std::vector<double>{1, 3}));
  EXPECT_NEAR(r.grain.F[0], 0.4, 1e-15);
  EXPECT_NEAR(r.phi, (0.4 * std::log(3.0) + std::log(2.0)) / std::log(6.0), 1e-14);
  EXPECT_NEAR(r.phi, 0.632112, 1e-6);

  // Time series: starts at release, increases, ends at the final state.
  const TimeSeries& ts = r.series;
  ASSERT_GE(ts.t.size(), 10u);
  EXPECT_EQ(ts.t.front(), 0.0);
  EXPECT_EQ(ts.t.back(), T);
  for (std::size_t k = 1; k < ts.t.size(); ++k) ASSERT_LT(ts.t[k - 1], ts.t[k]);
  EXPECT_EQ(ts.front.back(), r.L_inf);
  EXPECT_NEAR(ts.front.front(), 2.5, 1e-9);  // at release the block's right edge is at 2.5
  EXPECT_EQ(ts.fragments.front(), 4);
  EXPECT_EQ(ts.bonds_intact.back(), 2);
  // In free fall potential turns into kinetic energy: the budget closes to integration error.
  EXPECT_LT(r.energy_closure, 1e-6);
  EXPECT_GT(ts.potential.front(), ts.potential.back());
  EXPECT_EQ(r.steps, n);
}

TEST(Recorder, SamplesFollowTheSchedule) {
  Simulation s = free_fall_scene();
  AnalysisParams ap;
  ap.samples_per_decade = 10;
  CollapseRecorder rec{ap};
  s.add_observer(&rec);
  EXPECT_EQ(rec.next_sample(0), 1u);  // before the first sample it knows no dt
  s.step(3000);
  const SampleSchedule sch(ap, s.params().dt(), std::sqrt(100.5 / (2 * s.params().gravity)));
  std::vector<double> want{0.0};
  for (uint64_t st : sch.steps_until(3000)) want.push_back(double(st) * s.params().dt());
  EXPECT_EQ(rec.series().t, want);
}

std::string state_of(const CollapseRecorder& r) {
  std::ostringstream o;
  r.save(o);
  return o.str();
}

// Runs the free-fall scene to the end, checkpointing (Simulation + recorder) after `split` steps and
// continuing in fresh objects; returns the recorder's saved state.
std::string run_with_checkpoint_at(uint64_t split, uint64_t total) {
  Simulation b0 = free_fall_scene();
  CollapseRecorder rb0{AnalysisParams{}};
  b0.add_observer(&rb0);
  b0.step(split);
  std::stringstream sim_state, rec_state;
  b0.save(sim_state);
  rb0.save(rec_state);
  Simulation b = Simulation::load(sim_state);
  CollapseRecorder rb{AnalysisParams{}};
  rb.load(rec_state);
  b.add_observer(&rb);
  b.step(total - split);
  rb.finish(b, Outcome::AtRest);
  return state_of(rb);
}

TEST(Recorder, CheckpointAndResumeIsBitwiseIdentical) {
  const uint64_t total = two_metre_fall_steps(free_fall_scene());
  // Uninterrupted.
  Simulation a = free_fall_scene();
  CollapseRecorder ra{AnalysisParams{}};
  a.add_observer(&ra);
  a.step(total);
  ra.finish(a, Outcome::AtRest);
  const std::string want = state_of(ra);  // every byte of the state, the RunResult included

  // Interrupted between two samples, and exactly at a sample step.
  const SampleSchedule sch(AnalysisParams{}, a.params().dt(), std::sqrt(100.5 / (2 * a.params().gravity)));
  const std::vector<uint64_t> samples = sch.steps_until(total);
  ASSERT_GT(samples.size(), 20u);
  const uint64_t on_sample = samples[samples.size() / 2];
  const uint64_t between = on_sample + 7;
  ASSERT_FALSE(std::binary_search(samples.begin(), samples.end(), between));
  EXPECT_EQ(run_with_checkpoint_at(between, total), want);
  EXPECT_EQ(run_with_checkpoint_at(on_sample, total), want);
  // Step 0, every scheduled step, and the final state unless it is a scheduled step itself.
  const bool end_is_sample = std::binary_search(samples.begin(), samples.end(), total);
  EXPECT_EQ(ra.result().series.t.size(), 1 + samples.size() + (end_is_sample ? 0 : 1));
}

TEST(Recorder, LoadRefusesForeignStateAndOtherParameters) {
  CollapseRecorder rec{AnalysisParams{}};
  std::stringstream junk("not a recorder state at all");
  EXPECT_THROW(rec.load(junk), std::runtime_error);
  AnalysisParams other;
  other.displaced_ratio = 5;
  CollapseRecorder r2{other};
  std::stringstream st;
  r2.save(st);
  EXPECT_THROW(rec.load(st), std::runtime_error);
  EXPECT_THROW(rec.result(), std::logic_error);  // not finished
}

TEST(Recorder, RefusesToStartAfterRelease) {
  Simulation s = free_fall_scene();
  s.step(10);
  CollapseRecorder rec{AnalysisParams{}};
  EXPECT_THROW(rec.sample(s), std::logic_error);
}

TEST(Recorder, FinishBeforeReleaseRecordsTheOutcomeAndNoMeasurements) {
  Params prm;
  prm.particles = 50;
  Simulation s(prm);
  s.build_column();
  CollapseRecorder rec{AnalysisParams{}};
  rec.finish(s, Outcome::SettleFailed);  // as the engine does when settling gives up
  const RunResult r = rec.result();
  EXPECT_EQ(r.outcome, "settle_failed");
  EXPECT_TRUE(r.deposit.id.empty());
  EXPECT_TRUE(r.series.t.empty());
  EXPECT_TRUE(std::isnan(r.phi));
  EXPECT_TRUE(std::isnan(r.eta));
  EXPECT_TRUE(std::isnan(r.energy_closure));
  EXPECT_EQ(r.steps, 0u);
}

// A small real column (100 grains, soft contacts for speed), granular (Bo = 0): the whole protocol.
TEST(Recorder, SmallGranularColumnCollapse) {
  Params prm;
  prm.particles = 100;
  prm.a = 1.0;
  prm.kn = 1e8;
  Simulation s(prm);
  CollapseRecorder rec{AnalysisParams{}};
  s.add_observer(&rec);
  const Outcome o = s.run();
  ASSERT_EQ(o, Outcome::AtRest) << s.failure();
  const RunResult r = rec.result();
  EXPECT_EQ(r.outcome, "at_rest");
  EXPECT_EQ(r.deposit.id.size(), 100u);
  EXPECT_GT(r.L0, 0);
  EXPECT_GT(r.L_inf, r.L0);  // it spread
  EXPECT_GT(r.eta, 0);
  EXPECT_LT(r.H_inf, r.H0);
  EXPECT_EQ(r.bonds_made, 0);
  EXPECT_EQ(r.fragments, 100);  // no bonds: every grain is a fragment
  EXPECT_DOUBLE_EQ(r.eps_inf, 1.0);
  // Phi is 1 whenever some grain was displaced (all fragments are fine), NaN otherwise.
  bool any = false;
  for (uint8_t f : r.deposit.displaced) any = any || f;
  if (any)
    EXPECT_DOUBLE_EQ(r.phi, 1.0);
  else
    EXPECT_TRUE(std::isnan(r.phi));
  EXPECT_LT(r.energy_closure, 0.05);
  EXPECT_EQ(r.series.t.back(), r.t_end);
  EXPECT_EQ(r.series.front.back(), r.L_inf);
  // The front never lies left of the wall and ends where the deposit ends.
  for (double f : r.series.front) EXPECT_GT(f, 0);
  std::printf("[ column   ] N=100 a=%.2f: L0=%.2f H0=%.2f eta=%.3f H_inf=%.2f closure=%.2e samples=%zu steps=%llu\n",
              r.a, r.L0, r.H0, r.eta, r.H_inf, r.energy_closure, r.series.t.size(),
              static_cast<unsigned long long>(r.steps));
}

}  // namespace
}  // namespace talus
