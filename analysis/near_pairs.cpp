#include "analysis/near_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace talus {

PairIndices pairs_within_gap(std::span<const double> x, std::span<const double> z, std::span<const double> radius,
                             std::span<const uint8_t> member, double max_gap) {
  const std::size_t n = member.size();
  if (x.size() != n || z.size() != n || radius.size() != n)
    throw std::invalid_argument("pairs_within_gap: x, z, radius and member differ in length");
  if (!(max_gap >= 0) || !std::isfinite(max_gap)) throw std::invalid_argument("pairs_within_gap: max_gap must be >= 0");
  PairIndices out;
  std::vector<int32_t> ids;
  double r_max = 0, xmin = std::numeric_limits<double>::max(), zmin = xmin, xmax = -xmin, zmax = -xmin;
  for (std::size_t i = 0; i < n; ++i) {
    if (!member[i] || !std::isfinite(x[i]) || !std::isfinite(z[i])) continue;
    ids.push_back(static_cast<int32_t>(i));
    r_max = std::max(r_max, radius[i]);
    xmin = std::min(xmin, x[i]), xmax = std::max(xmax, x[i]);
    zmin = std::min(zmin, z[i]), zmax = std::max(zmax, z[i]);
  }
  if (ids.size() < 2) return out;
  const double cell = std::max(2 * r_max + max_gap, 1e-12);
  const auto ncx = static_cast<int64_t>((xmax - xmin) / cell) + 1;
  const auto ncz = static_cast<int64_t>((zmax - zmin) / cell) + 1;
  if (ncx * ncz > int64_t(64) * static_cast<int64_t>(ids.size()) + 1024)
    throw std::invalid_argument("pairs_within_gap: the members are spread too thinly for binning");
  auto cell_x = [&](int32_t i) { return std::min<int64_t>(ncx - 1, static_cast<int64_t>((x[i] - xmin) / cell)); };
  auto cell_z = [&](int32_t i) { return std::min<int64_t>(ncz - 1, static_cast<int64_t>((z[i] - zmin) / cell)); };
  // Counting sort of the members by cell (stable: in index order within a cell).
  std::vector<int64_t> start(static_cast<std::size_t>(ncx * ncz) + 1, 0);
  for (int32_t i : ids) ++start[cell_z(i) * ncx + cell_x(i) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int32_t> sorted(ids.size());
  {
    std::vector<int64_t> fill(start.begin(), start.end() - 1);
    for (int32_t i : ids) sorted[fill[cell_z(i) * ncx + cell_x(i)]++] = i;
  }
  for (int32_t i : ids) {
    const int64_t cx = cell_x(i), cz = cell_z(i);
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dx = -1; dx <= 1; ++dx) {
        const int64_t qx = cx + dx, qz = cz + dz;
        if (qx < 0 || qz < 0 || qx >= ncx || qz >= ncz) continue;
        const int64_t c = qz * ncx + qx;
        for (int64_t s = start[c]; s < start[c + 1]; ++s) {
          const int32_t j = sorted[s];
          if (j <= i) continue;  // each pair once, from its smaller index
          const double ddx = x[j] - x[i], ddz = z[j] - z[i];
          if (std::sqrt(ddx * ddx + ddz * ddz) - radius[i] - radius[j] <= max_gap) {
            out.first.push_back(i);
            out.second.push_back(j);
          }
        }
      }
  }
  // Sorted by (first, second) so that the list depends on the configuration only.
  std::vector<std::size_t> order(out.first.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return out.first[a] != out.first[b] ? out.first[a] < out.first[b] : out.second[a] < out.second[b];
  });
  PairIndices sorted_out;
  for (std::size_t k : order) sorted_out.first.push_back(out.first[k]), sorted_out.second.push_back(out.second[k]);
  return sorted_out;
}

}  // namespace talus
