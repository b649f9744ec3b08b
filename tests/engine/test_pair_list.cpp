// The cell list against a brute-force O(N^2) search, on random configurations and across
// rebuilds with reordering; springs and bonds follow their pair through the reordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "engine/pair_list.hpp"
#include "engine/rng.hpp"

using namespace talus;

namespace {

using IdPair = std::pair<int32_t, int32_t>;

std::set<IdPair> brute_force(const Particles& p, double cutoff) {
  std::set<IdPair> s;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (!p.mobile(i) && !p.mobile(j)) continue;
      const double gap = std::hypot(p.x[j] - p.x[i], p.z[j] - p.z[i]) - p.radius[i] - p.radius[j];
      if (gap < cutoff) s.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return s;
}

std::set<IdPair> listed(const Particles& p, const PairList& l) {
  std::set<IdPair> s;
  for (std::size_t q = 0; q < l.size(); ++q) {
    const int32_t a = p.id[l.first()[q]], b = p.id[l.second()[q]];
    EXPECT_TRUE(s.insert({std::min(a, b), std::max(a, b)}).second) << "pair listed twice";
  }
  return s;
}

Particles random_particles(uint64_t seed, int n, double width, double height) {
  Particles p;
  Rng rng(seed);
  for (int k = 0; k < n; ++k) {
    const Kind kind = k % 7 == 0 ? Kind::Floor : Kind::Mobile;
    p.add(rng.uniform(0, width), rng.uniform(0, height), rng.uniform(0.425, 0.575), 2500, kind);
  }
  return p;
}

}  // namespace

TEST(PairList, MatchesBruteForceOnRandomConfigurations) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    Particles p = random_particles(seed, 700, 40.0 + 10.0 * seed, 20.0);
    const double range = seed % 2 ? 0.125 : 0.0, skin = 0.1;
    PairList l;
    l.rebuild(p, range, skin, /*reorder=*/seed % 2 == 0);
    EXPECT_EQ(listed(p, l), brute_force(p, range + skin)) << "seed " << seed;
  }
}

// Both kinds of rebuild: with reordering (the simulation's) the new slots map to the old through the
// permutation; without, the slots stay.
class CarriesState : public ::testing::TestWithParam<bool> {};
INSTANTIATE_TEST_SUITE_P(PairList, CarriesState, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Reordering" : "InPlace"; });

TEST_P(CarriesState, MatchesBruteForceAcrossRebuildsAndCarriesState) {
  const bool reorder = GetParam();
  Particles p = random_particles(9, 500, 30.0, 30.0);
  PairList l;
  const double range = 0.125, skin = 0.1;
  l.rebuild(p, range, skin, reorder);
  // give every listed pair a spring value and every third a bond, remembered by ids
  std::map<IdPair, std::pair<double, uint8_t>> state;
  for (std::size_t q = 0; q < l.size(); ++q) {
    const int32_t a = p.id[l.first()[q]], b = p.id[l.second()[q]];
    const IdPair key{std::min(a, b), std::max(a, b)};
    l.spring_mut()[q] = 1e-3 * double(key.first + 1) + 1e-7 * double(key.second);
    l.bonded_mut()[q] = (key.first + key.second) % 3 == 0;
    state[key] = {l.spring()[q], l.bonded()[q]};
  }
  Rng rng(11);
  for (int round = 0; round < 5; ++round) {
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.mobile(k)) p.x[k] += rng.uniform(-0.04, 0.04), p.z[k] += rng.uniform(-0.04, 0.04);
    if (round == 2) p.add(15.0, 15.0, 0.5, 2500, Kind::Mobile);  // appended since: its pairs start afresh
    l.rebuild(p, range, skin, reorder);
    ASSERT_EQ(listed(p, l), brute_force(p, range + skin)) << "round " << round;
    for (std::size_t q = 0; q < l.size(); ++q) {
      const int32_t a = p.id[l.first()[q]], b = p.id[l.second()[q]];
      const auto it = state.find({std::min(a, b), std::max(a, b)});
      if (it == state.end()) {
        EXPECT_EQ(l.spring()[q], 0.0);
        EXPECT_EQ(l.bonded()[q], 0);
      } else {
        EXPECT_EQ(l.spring()[q], it->second.first);
        EXPECT_EQ(l.bonded()[q], it->second.second);
      }
    }
    // A pair that leaves the list loses its state (its contact ended; a bond cannot leave,
    // being within R_c < range + skin): remember only what is listed now.
    std::map<IdPair, std::pair<double, uint8_t>> now;
    for (std::size_t q = 0; q < l.size(); ++q) {
      const int32_t a = p.id[l.first()[q]], b = p.id[l.second()[q]];
      const IdPair key{std::min(a, b), std::max(a, b)};
      if (state.count(key)) now[key] = state[key];
    }
    state.swap(now);
  }
}

TEST(PairList, IncidenceListsEveryPairOfEveryParticleOnce) {
  Particles p = random_particles(5, 300, 20.0, 20.0);
  PairList l;
  l.rebuild(p, 0.125, 0.1, true);
  std::vector<int> seen(l.size(), 0);
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int32_t e = l.inc_start()[k]; e < l.inc_start()[k + 1]; ++e) {
      const int32_t q = l.inc_pair()[e] >> 1;
      const bool second = l.inc_pair()[e] & 1;
      EXPECT_EQ(second ? l.second()[q] : l.first()[q], int32_t(k));
      ++seen[q];
    }
  for (int c : seen) EXPECT_EQ(c, 2);
}

// A rebuild that throws before it has listed anything (here: a grain so far away that the bins cannot be
// counted) leaves the list as it was, springs and bonds included (the stepper relies on it).
TEST(PairList, ARebuildThatThrowsLeavesTheListAsItWas) {
  Particles p = random_particles(11, 400, 20.0, 20.0);
  PairList l;
  l.rebuild(p, 0.125, 0.1, true);
  l.rebuild(p, 0.125, 0.1, true);  // (the arrays set aside by a rebuild now hold a list too)
  for (std::size_t q = 0; q < l.size(); ++q) l.spring_mut()[q] = 1.0 + double(q), l.bonded_mut()[q] = q % 2;
  const std::vector<int32_t> first = l.first(), second = l.second(), start = l.inc_start(), inc = l.inc_pair();
  const std::vector<double> xi = l.spring();
  const std::vector<uint8_t> bonded = l.bonded();
  const std::size_t rebuilds = l.rebuilds();
  p.x[7] = 1e17;  // 1e18 bins: more bytes than the address space holds, refused before any is touched
  EXPECT_THROW(l.rebuild(p, 0.125, 0.3, true), std::exception);  // (bad_alloc, or length_error)
  EXPECT_EQ(l.rebuilds(), rebuilds);
  EXPECT_EQ(l.skin(), 0.1);
  EXPECT_EQ(l.first(), first);
  EXPECT_EQ(l.second(), second);
  EXPECT_EQ(l.spring(), xi);
  EXPECT_EQ(l.bonded(), bonded);
  EXPECT_EQ(l.inc_start(), start);
  EXPECT_EQ(l.inc_pair(), inc);
}

// The stepper bounds its halo walks by reach() (engine/stepper.cpp build_halo): it must be the largest
// span of a pair when the list is in slot order, and bound nothing when it is not.
TEST(PairList, ReachIsTheLargestSpanOfAListInSlotOrder) {
  Particles p = random_particles(7, 2000, 60.0, 30.0);
  PairList l;
  l.rebuild(p, 0.125, 0.1, true);
  int32_t span = 0;
  for (std::size_t q = 0; q < l.size(); ++q) {
    ASSERT_GT(l.second()[q], l.first()[q]) << "a reordering rebuild lists each pair from its smaller slot";
    if (q > 0) {
      ASSERT_GE(l.first()[q], l.first()[q - 1]) << "and in the order of that slot";
    }
    span = std::max(span, l.second()[q] - l.first()[q]);
  }
  EXPECT_EQ(l.reach(), span);
  EXPECT_LT(l.reach(), 400) << "a pair should span about two rows of bins, not the whole list";
  std::vector<uint8_t> keep(p.size(), 1);
  for (std::size_t k = 0; k < p.size(); k += 3) keep[k] = 0;
  l.compact(keep);  // keeps the order: the reach can only shrink
  EXPECT_LE(l.reach(), span);
  Particles u = random_particles(7, 2000, 60.0, 30.0);
  PairList unordered;
  unordered.rebuild(u, 0.125, 0.1, false);
  EXPECT_EQ(unordered.reach(), int32_t(u.size())) << "slots not in bin order: no bound";
}

// The skin edge (docs/stability.md): the list is rebuilt as soon as any grain has moved skin/2 since
// the last rebuild, so no contact can be missed between rebuilds, however small the skin. Checked
// against the brute-force search after every step of a bonded collapse's most violent phase, with a
// tiny skin (a rebuild every few steps) and a large one (rare rebuilds).
#include "engine/simulation.hpp"

TEST(PairList, NoContactMissedBetweenRebuildsAtAnySkin) {
  for (double skin : {0.01, 1.0}) {
    Params p;
    p.particles = 120;
    p.a = 2.0;
    p.bo = 5;
    p.skin = skin;
    Simulation s(p, 1);
    s.build_column();
    ASSERT_EQ(s.settle({}), Outcome::AtRest) << s.failure();
    s.release();
    const std::size_t rebuilds_before = s.pairs().rebuilds();
    const int steps = 40000;  // 0.15 s, 0.1 tau_ff: the wall is gone and the corner is falling
    for (int step = 0; step < steps; ++step) {
      s.step(1);
      if (step % 4) continue;  // every fourth step: the brute force is O(N^2)
      const std::set<IdPair> want = brute_force(s.particles(), 0.0), have = listed(s.particles(), s.pairs());
      for (const IdPair& q : want)
        ASSERT_TRUE(have.count(q)) << "skin " << skin << ": contact " << q.first << "-" << q.second
                                   << " missing from the list at step " << step;
    }
    const std::size_t rebuilds = s.pairs().rebuilds() - rebuilds_before;
    if (skin < 0.1) EXPECT_GT(rebuilds, 100u) << "the tiny skin must force frequent rebuilds";
    else EXPECT_LT(rebuilds, 10u);
    std::printf("skin %g R0: %zu rebuilds in %d steps\n", skin, rebuilds, steps);
  }
}

// Releasing the column removes the right wall's particles, which renumbers the slots. The springs of
// the settled contacts must go on in the same contacts: before the fix, the list kept the old slots,
// so the first rebuild read other particles' ids (and slots past the end) and gave springs to the wrong
// pairs.
TEST(PairList, ReleaseCarriesEachSpringToItsOwnContact) {
  Params p;
  p.particles = 150;
  p.a = 2.0;
  p.bo = 0;  // contacts only: every spring is a settled contact's
  Simulation s(p, 1);
  s.build_column();
  ASSERT_EQ(s.settle({}), Outcome::AtRest) << s.failure();
  auto springs = [](const Simulation& sim) {
    std::map<IdPair, double> m;
    const Particles& q = sim.particles();
    const PairList& l = sim.pairs();
    for (std::size_t e = 0; e < l.size(); ++e) {
      const int32_t a = q.id[l.first()[e]], b = q.id[l.second()[e]];
      if (l.spring()[e] != 0.0) m[{std::min(a, b), std::max(a, b)}] = l.spring()[e];
    }
    return m;
  };
  const std::map<IdPair, double> before = springs(s);
  std::set<int32_t> wall;
  for (std::size_t k = 0; k < s.particles().size(); ++k)
    if (s.particles().kind[k] == Kind::RightWall) wall.insert(s.particles().id[k]);
  ASSERT_FALSE(wall.empty());
  s.release();
  const std::map<IdPair, double> after = springs(s);
  std::size_t kept = 0, lost = 0, wrong = 0;
  for (const auto& [ids, xi] : before) {
    if (wall.count(ids.first) || wall.count(ids.second)) continue;  // the wall's contacts end with it
    ++kept;
    auto it = after.find(ids);
    // release() ends with a force call, which moves each spring by one step's slip (below 1e-8 m here,
    // springs are 1e-7 to 1e-6 m), while another contact's spring differs by its order of magnitude
    if (it == after.end())
      ++lost;
    else if (std::fabs(it->second - xi) > 0.01 * std::fabs(xi) + 1e-8)
      ++wrong;
  }
  EXPECT_EQ(lost, 0u) << "settled contacts whose spring was lost at release, of " << kept;
  EXPECT_EQ(wrong, 0u) << "settled contacts that got another's spring at release, of " << kept;
  EXPECT_GT(kept, 50u) << "the test needs settled contacts with springs";
}
