#include "analysis/fragments.hpp"

#include <limits>
#include <stdexcept>

namespace talus {

FragmentStats fragment_stats(std::span<const double> radius, const Clusters& fragments) {
  if (radius.size() != fragments.label.size())
    throw std::invalid_argument("fragment_stats: radius and the labelling differ in length");
  FragmentStats st;
  st.count = static_cast<int64_t>(fragments.count());
  const int32_t big = fragments.largest();
  st.largest = big == Clusters::kNone ? 0 : fragments.size[big];
  double v_fine = 0, v_all = 0;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    const int32_t l = fragments.label[i];
    if (l == Clusters::kNone) continue;
    const double v = sphere_volume(radius[i]);
    v_all += v;
    if (fragments.size[l] == 1) v_fine += v;
  }
  st.fine_fraction = v_all > 0 ? v_fine / v_all : std::numeric_limits<double>::quiet_NaN();
  return st;
}

std::vector<int32_t> fragment_size_of(const Clusters& fragments) {
  std::vector<int32_t> s(fragments.label.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (fragments.label[i] != Clusters::kNone) s[i] = static_cast<int32_t>(fragments.size[fragments.label[i]]);
  return s;
}

}  // namespace talus
