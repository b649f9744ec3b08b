// All pairs of members closer than a given gap, found by binning. The engine's Verlet list is
// complete only for the gaps it needs (contacts, and bonds up to R_c); measurements that ask for
// larger gaps (the near-contact variant of the main mass) build their own list here.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace talus {

struct PairIndices {
  std::vector<int32_t> first, second;  // first[p] < second[p]
};

// Every pair (i, j) of members with gap |r_j - r_i| - R_i - R_j <= max_gap (max_gap >= 0), in
// increasing (i, j) order. O(n) for a packing: square bins of side 2 max(R) + max_gap.
PairIndices pairs_within_gap(std::span<const double> x, std::span<const double> z, std::span<const double> radius,
                             std::span<const uint8_t> member, double max_gap);

}  // namespace talus
