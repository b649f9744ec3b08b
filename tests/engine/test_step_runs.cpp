// The stepping loop runs many steps in one parallel region, fuses the next step's first half kick into
// the gather, commits the state a step late and lets each thread compute again the pairs of other
// threads' blocks that reach its particles (engine/stepper.hpp). None of that may change a bit: how the
// steps are cut into runs, which pairs a thread computes twice, and where a run stops.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"
#include "scene.hpp"

using namespace talus;
using talus::test::expect_same_state;
using talus::test::same_bits;

namespace {

Params column_of(int particles) {
  Params p;
  p.particles = particles;
  p.a = 1.5;
  p.bo = 1;  // weak: bonds break during the steps below
  p.dt_factor = 0.03;
  p.quiet_tff = 1.0;
  return p;
}

Simulation settled(int particles) {
  Simulation sim(column_of(particles), 1);
  sim.build_column();
  if (sim.settle({}) != Outcome::AtRest) throw std::runtime_error("settle failed: " + sim.failure());
  return sim;
}

// Settled once per size and shared through copies.
const Simulation& settled_small() {
  static const Simulation s = settled(120);
  return s;
}
Simulation small() {
  Simulation s = settled_small();
  s.release();
  return s;
}
Simulation wide() {  // enough pair blocks (of 512) for each of two threads to own several
  static const Simulation s = settled(1200);
  Simulation w = s;
  w.release();
  return w;
}

// The largest overlap of any listed pair, from the positions (as the pair law computes it).
double largest_overlap(const Simulation& s) {
  const Particles& p = s.particles();
  double m = 0;
  for (std::size_t q = 0; q < s.pairs().size(); ++q) {
    const int32_t i = s.pairs().first()[q], j = s.pairs().second()[q];
    const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
    const double gap = std::sqrt(dx * dx + dz * dz) - (p.radius[i] + p.radius[j]);
    m = std::max(m, -gap);
  }
  return m;
}

}  // namespace

// Each run of steps starts with a first half kick of its own and ends with the state committed: cutting
// the same steps into runs of other lengths (down to one step) must give the same bits, with rebuilds
// and bond breaks falling inside runs and at their edges.
TEST(StepRuns, AnyCuttingOfTheStepsGivesTheSameBits) {
  constexpr uint64_t kSteps = 20000;
  Simulation whole = small();
  whole.set_threads(1);
  const std::size_t rebuilds = whole.pairs().rebuilds();
  whole.step(kSteps);
  EXPECT_GT(whole.pairs().rebuilds(), rebuilds + 2) << "the test should rebuild the list";
  EXPECT_GT(whole.bonds_made() - whole.bonds_intact(), 0) << "the test should break bonds";
  for (int threads : {1, 2}) {
    Simulation cut = small();
    cut.set_threads(threads);
    const uint64_t pieces[] = {1, 1, 2, 3, 7, 250, 1, 999};
    uint64_t done = 0;
    for (uint64_t k = 0; done < kSteps; ++k) {
      const uint64_t n = std::min(kSteps - done, pieces[k % std::size(pieces)]);
      cut.step(n);
      done += n;
    }
    SCOPED_TRACE("threads " + std::to_string(threads));
    expect_same_state(whole, cut);
  }
}

// The balancer's windows end at fixed step numbers; a window that ends with a run of steps is closed at
// the start of the next run. Runs of exactly a window's length (as `talus run` makes them at N = 10 000)
// must move the shares as one long run does, not leave them at their start (as before commit ca642fe).
TEST(StepRuns, RunsOfAWindowsLengthStillMoveTheShares) {
  for (uint64_t run : {uint64_t{LoadBalance::kWindow}, uint64_t{LoadBalance::kWindow} / 2, uint64_t{1}}) {
    Simulation s = wide();
    s.set_threads(2);
    ASSERT_EQ(s.stepper().balance().share(0), 0.5);
    ASSERT_EQ(s.steps() % LoadBalance::kWindow, 0u) << "the runs below should end on windows' ends";
    for (uint64_t done = 0; done < 5 * LoadBalance::kWindow; done += run) s.step(run);
    // measured times are never exactly equal: any update moves the shares off one half
    EXPECT_NE(s.stepper().balance().share(0), 0.5) << "runs of " << run << " steps";
    // and the balancer reads the speeds from the fractions of the pairs the split gave each thread
    EXPECT_GT(s.stepper().balance().worked(0), 0.0);
    EXPECT_GT(s.stepper().balance().worked(1), 0.0);
    EXPECT_NEAR(s.stepper().balance().worked(0) + s.stepper().balance().worked(1), 1.0, 1e-12);
  }
}

// With several pair blocks per thread, thread 1's particles have pairs in thread 0's blocks: it computes
// them again from the spring and bond state of the step's start. Its results must be its owner's.
TEST(StepRuns, HaloPairsAreComputedAsTheirOwnersComputeThem) {
  constexpr uint64_t kSteps = 3000;
  Simulation one = wide();
  one.set_threads(1);
  one.step(kSteps);
  ASSERT_GT(one.bonds_made() - one.bonds_intact(), 0) << "the test should break bonds";
  for (const std::vector<double>& shares : {std::vector<double>{0.5, 0.5}, {0.3, 0.7}, {0.75, 0.25}}) {
    Simulation two = wide();
    two.set_threads(2);
    two.stepper().balance_mut().pin(shares);
    two.step(kSteps);
    SCOPED_TRACE("shares " + std::to_string(shares[0]) + " / " + std::to_string(shares[1]));
    const StepBuffers& b = two.stepper().buffers();
    ASSERT_EQ(b.thread.size(), 2u);
    ASSERT_GT(b.split_q[1], 0u);
    ASSERT_LT(b.split_q[1], b.split_q[2]) << "each thread should own pair blocks";
    EXPECT_GT(b.thread[1].halo.pair.size(), 10u) << "thread 1 should have a halo";
    EXPECT_TRUE(b.thread[0].halo.pair.empty()) << "no pair of a later block reaches an earlier thread's particles";
    // The halo walk is bounded by the list's reach: it must find what a walk over all pairs finds (Halo.*
    // checks it, and the interior's end, on crafted lists under every kind of cut).
    const PairList& l = two.pairs();
    ASSERT_LT(l.reach(), int32_t(two.particles().size())) << "the bounded walk should be the one tested";
    std::vector<int32_t> brute;
    const std::size_t qlo = b.split_q[1] * kBlock, qhi = std::min(l.size(), b.split_q[2] * kBlock);
    for (std::size_t q = 0; q < l.size(); ++q) {
      const bool touches = (l.first()[q] >= b.split_k[1] && l.first()[q] < b.split_k[2]) ||
                           (l.second()[q] >= b.split_k[1] && l.second()[q] < b.split_k[2]);
      if (touches && (q < qlo || q >= qhi)) brute.push_back(int32_t(q));
    }
    std::vector<int32_t> halo = b.thread[1].halo.pair;
    std::sort(halo.begin(), halo.end());
    EXPECT_EQ(halo, brute);
    expect_same_state(one, two);
  }
}

// The overlap guard is checked after every step: a run of steps stops after the first step whose largest
// overlap passes the limit, whatever the threads, and leaves the state of that step's end.
TEST(StepRuns, ACollapseStopsAtTheFirstStepPastTheOverlapLimit) {
  // the first step past a limit a little above the overlaps at release, found one step at a time
  Simulation probe = small();
  const double limit = 1.5 * largest_overlap(probe);
  uint64_t first_past = 0;
  while (first_past == 0 && probe.steps() < 200000) {
    probe.step(1);
    if (largest_overlap(probe) > limit) first_past = probe.steps();
  }
  ASSERT_GT(first_past, 100u) << "the limit should be passed inside a run of steps, not at its start";
  for (int threads : {1, 2}) {
    Simulation run = settled_small();
    run.set_threads(threads);
    Params p = run.params();
    p.max_overlap_ratio = limit / p.radius;
    run.adopt_params(p);  // a guard setting: the settled column stays valid
    run.release();
    EXPECT_EQ(run.run({}), Outcome::Unstable);
    SCOPED_TRACE("threads " + std::to_string(threads));
    EXPECT_NE(run.failure().find("runaway overlap"), std::string::npos) << run.failure();
    EXPECT_EQ(run.steps(), first_past);
    EXPECT_GT(largest_overlap(run), limit);
    // and the state is that step's end, as one step at a time leaves it (one thread writes the state arrays
    // only where a run of steps ends: here inside one, at the step past the limit)
    expect_same_state(probe, run);
  }
}

// A rebuild that throws (here: the list names particles whose ids were swapped behind its back) ends the
// run at the step it was to start; the springs and bonds left are those of the last step done, whichever
// of their two copies that step wrote (the two offsets put the rebuild at an odd and an even step of the run).
TEST(StepRuns, ARebuildThatThrowsLeavesTheSpringsOfTheLastStepDone) {
  for (uint64_t offset : {0u, 1u}) {
    Simulation a = small();
    a.set_threads(2);
    a.step(100 + offset);
    Simulation b = a;
    std::swap(b.particles_mut().id[0], b.particles_mut().id[1]);
    EXPECT_THROW(b.step(20000), std::logic_error);
    ASSERT_LT(b.steps(), a.steps() + 20000);
    Simulation c = a;
    c.step(b.steps() - a.steps());
    SCOPED_TRACE("offset " + std::to_string(offset) + ", thrown at step " + std::to_string(b.steps()));
    EXPECT_TRUE(same_bits(b.pairs().spring(), c.pairs().spring()));
    EXPECT_TRUE(same_bits(b.pairs().bonded(), c.pairs().bonded()));
  }
}

// More threads than cores: the waits must sleep rather than spin for long (a slow run, not a wrong one).
TEST(StepRuns, MoreThreadsThanCoresGiveTheSameBits) {
  Simulation one = wide(), many = wide();
  one.set_threads(1);
  many.set_threads(5);
  one.step(1000);
  many.step(1000);
  expect_same_state(one, many);
}
