// The mobile particles in order of permanent id, and the pairs between them renumbered to that order:
// measuring in id order makes labels (fragments, main mass) independent of how the engine has reordered
// its slots since release. Used by the recorder's deposit and by the snapshots.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/pair_list.hpp"
#include "engine/particles.hpp"

namespace talus {

struct ByIdView {
  std::vector<int32_t> slot;  // slot of the r-th mobile particle (ascending id)
  std::vector<double> x, z, radius;
  std::vector<int32_t> first, second;  // pairs of mobile particles, as ranks into slot
  std::vector<uint8_t> bonded;
};

ByIdView mobile_by_id(const Particles& p, const PairList& pairs);

}  // namespace talus
