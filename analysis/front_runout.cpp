#include "analysis/front_runout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace talus {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double cluster_front(std::span<const double> x, std::span<const double> radius, const Clusters& clusters,
                     int32_t label) {
  if (x.size() != clusters.label.size() || radius.size() != clusters.label.size())
    throw std::invalid_argument("cluster_front: x, radius and the labelling differ in length");
  double front = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (clusters.label[i] == label && label != Clusters::kNone) {
      front = std::max(front, x[i] + radius[i]);
      any = true;
    }
  return any ? front : kNaN;
}

MainMass main_mass(std::span<const double> x, std::span<const double> radius, const Clusters& contacts,
                   std::span<const int32_t> tie_key) {
  MainMass m;
  m.label = contacts.largest();
  if (m.label != Clusters::kNone && !tie_key.empty()) {
    if (tie_key.size() != contacts.label.size())
      throw std::invalid_argument("main_mass: tie_key and the labelling differ in length");
    const int64_t big = contacts.size[m.label];
    std::vector<int32_t> min_key(contacts.count(), std::numeric_limits<int32_t>::max());
    for (std::size_t i = 0; i < tie_key.size(); ++i) {
      const int32_t l = contacts.label[i];
      if (l != Clusters::kNone && contacts.size[l] == big) min_key[l] = std::min(min_key[l], tie_key[i]);
    }
    for (std::size_t c = 0; c < contacts.count(); ++c)
      if (contacts.size[c] == big && min_key[c] < min_key[m.label]) m.label = static_cast<int32_t>(c);
  }
  if (m.label == Clusters::kNone) {
    m.front = kNaN;
    return m;
  }
  m.size = contacts.size[m.label];
  m.front = cluster_front(x, radius, contacts, m.label);
  return m;
}

double deposit_height(std::span<const double> z, std::span<const double> radius, std::span<const uint8_t> member) {
  if (z.size() != member.size() || radius.size() != member.size())
    throw std::invalid_argument("deposit_height: z, radius and member differ in length");
  double h = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (std::size_t i = 0; i < z.size(); ++i)
    if (member[i]) {
      h = std::max(h, z[i] + radius[i]);
      any = true;
    }
  return any ? h : kNaN;
}

double normalised_runout(double L_inf, double L0) {
  if (!(L0 > 0)) throw std::invalid_argument("normalised_runout: L0 must be > 0");
  return (L_inf - L0) / L0;
}

}  // namespace talus
