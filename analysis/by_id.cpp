#include "analysis/by_id.hpp"

#include <algorithm>

namespace talus {

ByIdView mobile_by_id(const Particles& p, const PairList& pairs) {
  ByIdView v;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.kind[k] == Kind::Mobile) v.slot.push_back(static_cast<int32_t>(k));
  std::sort(v.slot.begin(), v.slot.end(), [&](int32_t a, int32_t b) { return p.id[a] < p.id[b]; });
  std::vector<int32_t> rank(p.size(), -1);
  for (std::size_t r = 0; r < v.slot.size(); ++r) {
    const int32_t k = v.slot[r];
    rank[k] = static_cast<int32_t>(r);
    v.x.push_back(p.x[k]);
    v.z.push_back(p.z[k]);
    v.radius.push_back(p.radius[k]);
  }
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const int32_t i = rank[pairs.first()[q]], j = rank[pairs.second()[q]];
    if (i < 0 || j < 0) continue;
    v.first.push_back(i);
    v.second.push_back(j);
    v.bonded.push_back(pairs.bonded()[q]);
  }
  return v;
}

}  // namespace talus
