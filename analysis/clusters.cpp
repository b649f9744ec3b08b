#include "analysis/clusters.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace talus {

void UnionFind::reset(std::size_t n) {
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0);
  size_.assign(n, 1);
}

int32_t UnionFind::find(int32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving: every other node points to its grandparent
    i = parent_[i];
  }
  return i;
}

bool UnionFind::unite(int32_t a, int32_t b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  if (size_[a] < size_[b]) std::swap(a, b);  // the smaller tree goes under the larger
  parent_[b] = a;
  size_[a] += size_[b];
  return true;
}

int32_t Clusters::largest() const {
  int32_t best = kNone;
  int64_t best_size = 0;
  for (std::size_t c = 0; c < size.size(); ++c)
    if (size[c] > best_size) {  // strict: the first (smallest) label wins a tie
      best_size = size[c];
      best = static_cast<int32_t>(c);
    }
  return best;
}

Clusters label_clusters(UnionFind& uf, std::span<const uint8_t> member) {
  const std::size_t n = member.size();
  if (uf.size() != n) throw std::invalid_argument("label_clusters: union-find and member mask differ in size");
  Clusters c;
  c.label.assign(n, Clusters::kNone);
  // Scanning indices in increasing order hands out labels in order of each set's smallest member.
  std::vector<int32_t> label_of_root(n, Clusters::kNone);
  for (std::size_t i = 0; i < n; ++i) {
    if (!member[i]) continue;
    const int32_t root = uf.find(static_cast<int32_t>(i));
    int32_t& l = label_of_root[root];
    if (l == Clusters::kNone) {
      l = static_cast<int32_t>(c.size.size());
      c.size.push_back(0);
    }
    c.label[i] = l;
    ++c.size[l];
  }
  return c;
}

namespace {
void check_pairs(std::size_t n, std::span<const int32_t> first, std::span<const int32_t> second) {
  if (first.size() != second.size()) throw std::invalid_argument("clusters: first and second differ in length");
  for (std::size_t p = 0; p < first.size(); ++p)
    if (first[p] < 0 || second[p] < 0 || static_cast<std::size_t>(first[p]) >= n ||
        static_cast<std::size_t>(second[p]) >= n)
      throw std::invalid_argument("clusters: pair " + std::to_string(p) + " names a particle out of range");
}
}  // namespace

Clusters contact_clusters(std::span<const double> x, std::span<const double> z,
                          std::span<const double> radius, std::span<const uint8_t> member,
                          std::span<const int32_t> first, std::span<const int32_t> second, double max_gap) {
  const std::size_t n = member.size();
  if (!(max_gap >= 0)) throw std::invalid_argument("contact_clusters: max_gap must be >= 0");
  if (x.size() != n || z.size() != n || radius.size() != n)
    throw std::invalid_argument("contact_clusters: x, z, radius and member differ in length");
  check_pairs(n, first, second);
  UnionFind uf(n);
  for (std::size_t p = 0; p < first.size(); ++p) {
    const int32_t i = first[p], j = second[p];
    if (!member[i] || !member[j]) continue;
    const double dx = x[j] - x[i], dz = z[j] - z[i];
    // The overlap exactly as docs/physics.md writes it, so that "touching" means the same everywhere.
    const double overlap = radius[i] + radius[j] - std::sqrt(dx * dx + dz * dz);
    if (overlap >= -max_gap) uf.unite(i, j);
  }
  return label_clusters(uf, member);
}

Clusters bond_clusters(std::span<const uint8_t> member, std::span<const int32_t> first,
                       std::span<const int32_t> second, std::span<const uint8_t> bonded) {
  const std::size_t n = member.size();
  if (bonded.size() != first.size()) throw std::invalid_argument("bond_clusters: bonded and first differ in length");
  check_pairs(n, first, second);
  UnionFind uf(n);
  for (std::size_t p = 0; p < first.size(); ++p)
    if (bonded[p] == 1 && member[first[p]] && member[second[p]]) uf.unite(first[p], second[p]);
  return label_clusters(uf, member);
}

}  // namespace talus
