// The halo and interior bounds of a thread's range (engine/halo.hpp) against their definitions, walked
// over every pair: on crafted lists where many pairs span exactly the list's reach (so that an
// off-by-one in the bounded walks shows), under cuts anywhere (inside a particle's pairs, empty ranges,
// the first and last ranges), and on a list not in slot order (the full walks).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "engine/halo.hpp"
#include "engine/rng.hpp"

using namespace talus;

namespace {

// A list restored verbatim from pairs (first, second) over n particles.
PairList list_of(std::size_t n, const std::vector<int32_t>& first, const std::vector<int32_t>& second) {
  PairList::Raw raw;
  raw.first = first, raw.second = second;
  raw.xi.assign(first.size(), 0.0), raw.bonded.assign(first.size(), 0);
  raw.x_ref.assign(n, 0.0), raw.z_ref.assign(n, 0.0);
  std::vector<int32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  PairList l;
  l.restore(raw, ids);
  return l;
}

// Slot order: every particle k pairs with some of k + 1 .. k + span, always with k + span when it exists
// (the reach is then exactly `span`, and most particles have a pair that long).
PairList ordered_list(std::size_t n, int32_t span, uint64_t seed) {
  Rng rng(seed);
  std::vector<int32_t> first, second;
  for (int32_t k = 0; k < int32_t(n); ++k)
    for (int32_t d = 1; d <= span && k + d < int32_t(n); ++d)
      if (d == span || rng.uniform(0, 1) < 0.3) first.push_back(k), second.push_back(k + d);
  return list_of(n, first, second);
}

struct Expected {
  std::vector<int32_t> halo;
  std::size_t interior_end;
};

Expected by_definition(const PairList& l, const PairRange& r) {
  Expected e;
  for (std::size_t q = 0; q < l.size(); ++q) {
    const int32_t a = l.first()[q], b = l.second()[q];
    const bool touches = (a >= r.klo && a < r.khi) || (b >= r.klo && b < r.khi);
    if (touches && (q < r.qlo || q >= r.qhi)) e.halo.push_back(int32_t(q));
  }
  e.interior_end = r.qlo;
  while (e.interior_end < r.qhi) {
    const int32_t a = l.first()[e.interior_end], b = l.second()[e.interior_end];
    if (!(a >= r.klo && a < r.khi && b >= r.klo && b < r.khi)) break;  // both particles its own
    ++e.interior_end;
  }
  return e;
}

// The ranges of threads cut at pairs `cuts` (non-decreasing), the particles as the stepper gives them
// (engine/stepper.cpp resplit): a range's first particle is its first pair's `first`, never before the
// previous range's.
std::vector<PairRange> ranges(const PairList& l, std::size_t n, const std::vector<std::size_t>& cuts) {
  std::vector<std::size_t> q{0};
  q.insert(q.end(), cuts.begin(), cuts.end());
  q.push_back(l.size());
  std::vector<int32_t> k{0};
  for (std::size_t t = 1; t + 1 < q.size(); ++t)
    k.push_back(std::max(k.back(), q[t] < l.size() ? l.first()[q[t]] : int32_t(n)));
  k.push_back(int32_t(n));
  std::vector<PairRange> out;
  for (std::size_t t = 0; t + 1 < q.size(); ++t) out.push_back({q[t], q[t + 1], k[t], k[t + 1]});
  return out;
}

void expect_by_definition(const PairList& l, std::size_t n, const std::vector<std::size_t>& cuts) {
  const std::size_t bound = halo_bound(l, n);
  for (const PairRange& r : ranges(l, n, cuts)) {
    SCOPED_TRACE("pairs [" + std::to_string(r.qlo) + ", " + std::to_string(r.qhi) + "), particles [" +
                 std::to_string(r.klo) + ", " + std::to_string(r.khi) + ")");
    Halo h;
    const std::size_t interior_end = find_halo(l, n, r, h);
    const Expected e = by_definition(l, r);
    EXPECT_EQ(interior_end, e.interior_end);
    std::vector<int32_t> got = h.pair;
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, e.halo);
    EXPECT_LE(h.pair.size(), bound) << "the reserve of engine/stepper.cpp would not hold it";
    for (std::size_t o = 0; o < h.pair.size(); ++o) {
      EXPECT_EQ(h.first[o], l.first()[h.pair[o]]);
      EXPECT_EQ(h.second[o], l.second()[h.pair[o]]);
    }
  }
}

}  // namespace

TEST(Halo, MatchesItsDefinitionWhenPairsSpanTheWholeReach) {
  for (int32_t span : {1, 2, 5, 17}) {
    const std::size_t n = 400;
    const PairList l = ordered_list(n, span, 3 + span);
    ASSERT_EQ(l.reach(), span);
    SCOPED_TRACE("span " + std::to_string(span));
    Rng rng(span);
    for (int trial = 0; trial < 60; ++trial) {
      std::vector<std::size_t> cuts;
      for (int c = 0; c < 1 + trial % 4; ++c) cuts.push_back(std::size_t(rng.uniform(0, double(l.size()))));
      if (trial % 7 == 0) cuts.push_back(cuts.back());   // an empty range
      if (trial % 11 == 0) cuts.push_back(l.size());     // an empty last range
      std::sort(cuts.begin(), cuts.end());
      expect_by_definition(l, n, cuts);
    }
    // every cut inside the pairs of one particle (its first pair, its second, ...), two threads
    for (std::size_t c = 0; c < l.size(); c += 1 + l.size() / 97) expect_by_definition(l, n, {c});
  }
}

// A pair of a range's own whose `first` belongs to a later range is not interior, even when its `second`
// is the range's (a list not in slot order; the later range computes it again in its halo).
TEST(Halo, APairReachingALaterRangeFromItsFirstIsNotInterior) {
  const PairList l = list_of(10, {0, 6, 4, 5}, {1, 2, 5, 6});
  ASSERT_EQ(l.reach(), 10);
  Halo h;
  EXPECT_EQ(find_halo(l, 10, PairRange{0, 2, 0, 4}, h), 1u);
  expect_by_definition(l, 10, {2});
}

TEST(Halo, AListNotInSlotOrderGetsTheFullWalk) {
  const std::size_t n = 300;
  const PairList ordered = ordered_list(n, 6, 8);
  std::vector<int32_t> first = ordered.first(), second = ordered.second();
  Rng rng(5);
  for (std::size_t q = 0; q < first.size(); ++q) {  // shuffled, and some pairs listed from their larger slot
    const auto o = std::size_t(rng.uniform(0, double(q + 1)));
    std::swap(first[q], first[std::min(o, q)]), std::swap(second[q], second[std::min(o, q)]);
    if (rng.uniform(0, 1) < 0.3) std::swap(first[q], second[q]);
  }
  const PairList l = list_of(n, first, second);
  ASSERT_EQ(l.reach(), int32_t(n));
  for (std::size_t c = 0; c < l.size(); c += 1 + l.size() / 41) expect_by_definition(l, n, {c, std::min(l.size(), c + 200)});
}
