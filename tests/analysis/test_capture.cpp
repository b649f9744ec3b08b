// The capture observer (analysis/capture.hpp) on hand-made engine scenes: a bond pulled apart breaks at
// a time known in closed form and the crack record names it and brackets that time; snapshots hold
// every grain by id on their schedule; a count of snapshots stays near the count, evenly spaced; a
// checkpoint/resume gives the same bytes; and watching a run changes none of its bits.
#include <algorithm>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "analysis/capture.hpp"
#include "analysis/recorder.hpp"
#include "engine/simulation.hpp"

namespace talus {
namespace {

// Free fall from z = 100 m (no floor): only the bonds act. Grains of radius R0 (mass m0), Bo = 1, so a
// bond pulls each partner with C = m0 g.
//   ids 0, 1: touching at x = 0, 1, moving apart at vx = -v, +v: the bond decelerates each at g, the gap
//             grows as 2 v t - g t^2 and the bond breaks when it exceeds R_c = 0.25 R0
//   ids 2, 3: touching at x = 50, 51, at rest: the bond holds
constexpr double kV = 5.0;
Simulation pulled_pair_scene() {
  Params prm;
  prm.bo = 1;
  prm.polydispersity = 0;
  Simulation s(prm);
  Particles& p = s.particles_mut();
  const double xs[4] = {0, 1, 50, 51}, vs[4] = {-kV, kV, 0, 0};
  for (int i = 0; i < 4; ++i) {
    p.add(xs[i], 100.0, prm.radius, prm.density, Kind::Mobile);
    p.vx[i] = vs[i];
  }
  s.begin_free_run();
  return s;
}

AnalysisParams cracks_every(double tff) {
  AnalysisParams ap;
  ap.crack_dt_tff = tff;
  return ap;
}

TEST(Capture, CrackRecordNamesTheBrokenBondAndBracketsItsTime) {
  Simulation s = pulled_pair_scene();
  ASSERT_EQ(s.bonds_made(), 2);
  CaptureRecorder cap{cracks_every(0.001)};
  s.add_observer(&cap);
  const double g = s.params().gravity, rc = s.params().bond_range();
  const double t_break = (2 * kV - std::sqrt(4 * kV * kV - 4 * g * rc)) / (2 * g);  // 2 v t - g t^2 = R_c
  s.step(static_cast<uint64_t>(3 * t_break / s.params().dt()));
  cap.finish(s, Outcome::AtRest);
  ASSERT_EQ(s.bonds_intact(), 1);
  const CrackRecord& c = cap.cracks();
  EXPECT_TRUE(c.recorded);
  EXPECT_EQ(c.bonds_at_release, 2);
  ASSERT_EQ(c.t.size(), 1u);
  EXPECT_EQ(c.a[0], 0);
  EXPECT_EQ(c.b[0], 1);
  // It broke in (t_intact, t], one check apart; the contact's push at the start moves it by far less.
  EXPECT_LT(c.t_intact[0], t_break);
  EXPECT_GE(c.t[0], t_break);
  EXPECT_NEAR(c.t[0] - c.t_intact[0], c.dt_check, 1e-12);
  EXPECT_NEAR(c.dt_check, 0.001 * std::sqrt(100.5 / (2 * g)), s.params().dt());
  EXPECT_TRUE(cap.snapshots().empty());  // none asked for
}

// Six grains falling freely, as in test_recorder.cpp: a bonded chain 2-3-4 and singletons, added out of
// bin order so that slots and ids differ from release on.
Simulation free_fall_scene() {
  Params prm;
  prm.bo = 10;
  Simulation s(prm);
  Particles& p = s.particles_mut();
  const double xs[6] = {30, -30, 0, 1, 2, -60}, vs[6] = {20, 0, 10, 10, 10, -10};
  for (int i = 0; i < 6; ++i) {
    p.add(xs[i], 100.0, prm.radius, prm.density, Kind::Mobile);
    p.vx[i] = vs[i];
  }
  s.begin_free_run();
  return s;
}

TEST(Capture, SnapshotsHoldEveryGrainByIdOnTheirSchedule) {
  Simulation s = free_fall_scene();
  AnalysisParams ap;
  ap.snapshot_every_tff = 0.002;
  CaptureRecorder cap{ap};
  s.add_observer(&cap);
  const uint64_t every = cap.snapshot_interval();  // 0 until the first sample
  EXPECT_EQ(every, 0u);
  const uint64_t total = 2000;
  s.step(total);
  cap.finish(s, Outcome::AtRest);
  const uint64_t k = cap.snapshot_interval();
  EXPECT_EQ(k, static_cast<uint64_t>(std::llround(0.002 * std::sqrt(100.5 / (2 * s.params().gravity)) / s.params().dt())));
  const std::vector<Snapshot>& sn = cap.snapshots();
  ASSERT_EQ(sn.size(), total / k + 1 + (total % k ? 1 : 0));  // step 0, every k steps, and the final state
  for (std::size_t i = 0; i + 1 < sn.size(); ++i) EXPECT_EQ(sn[i].step, i * k);
  EXPECT_EQ(sn.back().step, total);
  EXPECT_EQ(sn.back().t, s.time());
  const Particles& p = s.particles();
  for (const Snapshot& x : sn) {
    ASSERT_EQ(x.id, (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(x.fragment_size, (std::vector<int32_t>{1, 1, 3, 3, 3, 1}));
    EXPECT_EQ(x.bonds, (std::vector<int32_t>{0, 0, 1, 2, 1, 0}));
    for (double z0 : x.z0) EXPECT_EQ(z0, 100.0);
    // the bond list: rows 2-3 and 3-4, smaller row first
    std::vector<std::pair<int32_t, int32_t>> bonds;
    for (std::size_t q = 0; q < x.bond_a.size(); ++q) bonds.emplace_back(x.bond_a[q], x.bond_b[q]);
    std::sort(bonds.begin(), bonds.end());
    EXPECT_EQ(bonds, (std::vector<std::pair<int32_t, int32_t>>{{2, 3}, {3, 4}}));
  }
  // The final snapshot is the state, grain by grain through the id map.
  for (std::size_t slot = 0; slot < p.size(); ++slot) {
    const int32_t id = p.id[slot];
    EXPECT_EQ(sn.back().x[id], p.x[slot]);
    EXPECT_EQ(sn.back().z[id], p.z[slot]);
    EXPECT_EQ(sn.back().vx[id], p.vx[slot]);
    EXPECT_EQ(sn.back().vz[id], p.vz[slot]);
    EXPECT_EQ(sn.back().omega[id], p.omega[slot]);
    EXPECT_EQ(sn.back().radius[id], p.radius[slot]);
  }
  // The first one is the release: id 1 stands still at x = -30.
  EXPECT_EQ(sn.front().x[1], -30.0);
  EXPECT_EQ(sn.front().vx[0], 20.0);
}

TEST(Capture, ACountOfSnapshotsStaysNearItAndEvenlySpaced) {
  for (int64_t count : {3, 10}) {
    SCOPED_TRACE(count);
    Simulation s = free_fall_scene();
    AnalysisParams ap;
    ap.snapshots = count;
    CaptureRecorder cap{ap};
    s.add_observer(&cap);
    s.step(30000);  // 1.5 tau_ff: the interval doubles several times
    cap.finish(s, Outcome::AtRest);
    const std::vector<Snapshot>& sn = cap.snapshots();
    ASSERT_GE(sn.size(), 2u);
    const std::size_t kept = sn.size() - (sn.back().step % cap.snapshot_interval() ? 1 : 0);  // without the final
    EXPECT_GE(double(kept), 0.75 * count);
    EXPECT_LE(double(kept), 1.5 * count + 1);
    for (std::size_t i = 0; i < kept; ++i) EXPECT_EQ(sn[i].step, i * cap.snapshot_interval());
    for (const Snapshot& x : sn) EXPECT_EQ(x.id.size(), 6u);  // thinning keeps whole snapshots, the first too
    EXPECT_EQ(sn.back().step, 30000u);
    EXPECT_GT(cap.snapshot_interval(), static_cast<uint64_t>(std::llround(0.01 * 2.2634 / s.params().dt())));
  }
}

std::string state_of(const CaptureRecorder& r) {
  std::ostringstream o;
  r.save(o);
  return o.str();
}

AnalysisParams everything() {
  AnalysisParams ap;
  ap.snapshots = 4;
  ap.crack_dt_tff = 0.0005;
  return ap;
}

// The pulled pair with snapshots and cracks, checkpointed after `split` steps and continued in fresh objects.
std::string run_with_checkpoint_at(uint64_t split, uint64_t total) {
  Simulation a = pulled_pair_scene();
  CaptureRecorder ca{everything()};
  a.add_observer(&ca);
  a.step(split);
  std::stringstream sim_state, cap_state;
  a.save(sim_state);
  ca.save(cap_state);
  Simulation b = Simulation::load(sim_state);
  CaptureRecorder cb{everything()};
  cb.load(cap_state);
  b.add_observer(&cb);
  b.step(total - split);
  cb.finish(b, Outcome::AtRest);
  return state_of(cb);
}

TEST(Capture, CheckpointAndResumeIsBitwiseIdentical) {
  const uint64_t total = 4000;
  Simulation a = pulled_pair_scene();
  CaptureRecorder ca{everything()};
  a.add_observer(&ca);
  a.step(total);
  ca.finish(a, Outcome::AtRest);
  ASSERT_EQ(ca.cracks().t.size(), 1u);
  const std::string want = state_of(ca);
  for (uint64_t split : {1ull, 500ull, 1000ull, 1111ull, 3999ull}) {
    SCOPED_TRACE(split);
    EXPECT_EQ(run_with_checkpoint_at(split, total), want);
  }
  // and a state with other output parameters is refused
  CaptureRecorder other{cracks_every(0.01)};
  std::stringstream st(want);
  EXPECT_THROW(other.load(st), std::runtime_error);
  std::stringstream junk("not a capture state");
  EXPECT_THROW(other.load(junk), std::runtime_error);
}

TEST(Capture, WatchingARunChangesNoneOfItsBits) {
  auto final_state = [](bool watched) {
    Simulation s = pulled_pair_scene();
    CollapseRecorder rec{AnalysisParams{}};
    s.add_observer(&rec);
    CaptureRecorder cap{everything()};
    if (watched) s.add_observer(&cap);
    s.step(4000);
    std::ostringstream o;
    s.save(o);
    return o.str();
  };
  EXPECT_EQ(final_state(true), final_state(false));
}

TEST(Capture, RefusesToStartAfterReleaseAndBothKindsOfSchedule) {
  Simulation s = free_fall_scene();
  s.step(10);
  CaptureRecorder cap{cracks_every(0.01)};
  EXPECT_THROW(cap.sample(s), std::logic_error);
  AnalysisParams both;
  both.snapshots = 10;
  both.snapshot_every_tff = 0.5;
  EXPECT_NE(both.check().find("not both"), std::string::npos) << both.check();
  EXPECT_THROW(CaptureRecorder{both}, std::invalid_argument);
}

}  // namespace
}  // namespace talus
