// Which pairs a thread of the stepping loop computes again (its halo) and where its interior pairs end
// (engine/stepper.hpp), for one thread's range of the pair list: its pairs [qlo, qhi), its particles
// [klo, khi).
//
// The halo is every pair of other threads' ranges that touches one of its particles, each once. The
// interior is the prefix of its pairs whose two particles are its own: from qlo up to the first pair
// that fails that (a later thread computes such a pair in its halo, and reads the lines of both).
//
// In a list in slot order (PairList::reach < the particle count) both lie within `reach` slots of the
// range's ends: pairs of earlier ranges have first <= first[qlo] <= klo, so they touch only particles up
// to klo + reach (that one only from klo, where the walk finds the pair first: the walk's last particle is
// one more than it needs, which the tests cannot tell from a walk one shorter); pairs of later ranges have first >= khi and touch none; and a pair of its own with
// first < khi - reach has second < khi. So the walks cover those slots only (at a new split every
// LoadBalance::kWindow steps, walking all 5 000 particles' pairs of the standard column took 60 us:
// docs/performance.md, "The halo"). A list not in slot order gets the full walks.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pair_list.hpp"

namespace talus {

struct PairRange {
  std::size_t qlo = 0, qhi = 0;  // its pairs
  int32_t klo = 0, khi = 0;      // its particles
};

struct Halo {
  std::vector<int32_t> pair, first, second;  // the halo's pairs, in pair order, and their two slots
};

// Fills `halo` (cleared first; it grows only up to its capacity when reserved to halo_bound) and returns
// where the interior ends. `n` is the number of particles the list was built for.
inline std::size_t find_halo(const PairList& l, std::size_t n, const PairRange& r, Halo& halo) {
  halo.pair.clear(), halo.first.clear(), halo.second.clear();
  const int32_t* first = l.first().data();
  const int32_t* second = l.second().data();
  const int32_t* start = l.inc_start().data();
  const int32_t* inc = l.inc_pair().data();
  const int64_t reach = l.reach();
  const bool ordered = reach < static_cast<int64_t>(n);
  std::size_t q = r.qlo;
  if (ordered && q < r.qhi && first[q] >= r.klo)  // the pairs with first < khi - reach are all interior
    q = static_cast<std::size_t>(std::lower_bound(first + r.qlo, first + r.qhi, r.khi - reach) - first);
  while (q < r.qhi && first[q] >= r.klo && first[q] < r.khi && second[q] >= r.klo && second[q] < r.khi) ++q;
  const std::size_t interior_end = q;
  const int32_t kend = ordered ? static_cast<int32_t>(std::min<int64_t>(r.khi, r.klo + reach + 1)) : r.khi;
  for (int32_t k = r.klo; k < kend; ++k)
    for (int32_t e = start[k]; e < start[k + 1]; ++e) {
      q = static_cast<std::size_t>(inc[e] >> 1);
      if (q >= r.qlo && q < r.qhi) continue;
      // a pair with both particles here is listed from its `first`
      if ((inc[e] & 1) && first[q] >= r.klo && first[q] < r.khi) continue;
      halo.pair.push_back(static_cast<int32_t>(q));
    }
  // in pair order, the order in which its particles add their pairs (std::sort allocates nothing)
  std::sort(halo.pair.begin(), halo.pair.end());
  for (const int32_t h : halo.pair) halo.first.push_back(first[h]), halo.second.push_back(second[h]);
  return interior_end;
}

// The most pairs a halo of this list can hold, whatever the range: every halo pair is an incidence of
// one of reach + 1 consecutive particles (all of them for a list not in slot order).
inline std::size_t halo_bound(const PairList& l, std::size_t n) {
  const int32_t* start = l.inc_start().data();
  const auto span = static_cast<std::size_t>(l.reach()) + 1;
  std::size_t most = 0;
  for (std::size_t k = 0; k < n; ++k) most = std::max<std::size_t>(most, start[std::min(n, k + span)] - start[k]);
  return most;
}

}  // namespace talus
