// Connected components of particles: a union-find and the two graphs the analysis needs,
// contacts (the main mass, docs/measurements.md) and intact bonds (fragments). Everything works on plain
// arrays indexed like the engine's slots, so that tests can build configurations by hand.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace talus {

// Disjoint sets over 0..n-1 with path halving and union by size: a pass over P pairs costs
// O(P alpha(n)), i.e. linear in practice.
class UnionFind {
 public:
  explicit UnionFind(std::size_t n = 0) { reset(n); }
  void reset(std::size_t n);           // n singletons
  int32_t find(int32_t i);             // representative of i's set (halves the path on the way)
  bool unite(int32_t a, int32_t b);    // merges the sets of a and b; false if already one
  int32_t set_size(int32_t i) { return size_[find(i)]; }
  std::size_t size() const { return parent_.size(); }

 private:
  std::vector<int32_t> parent_, size_;
};

// A labelling of the members of a graph. Labels are 0..count()-1, ordered by the smallest index
// of their members (the cluster holding the lowest-indexed member is 0), so that the labelling
// depends only on the input, never on the order of the pairs.
struct Clusters {
  static constexpr int32_t kNone = -1;  // label of an index that is not a member
  std::vector<int32_t> label;           // per index
  std::vector<int64_t> size;            // per label: number of members
  std::size_t count() const { return size.size(); }
  // Label of the largest cluster; a tie goes to the smaller label; kNone when there is none.
  int32_t largest() const;
};

// Labels the sets of `uf` restricted to the indices with member[i] != 0.
Clusters label_clusters(UnionFind& uf, std::span<const uint8_t> member);

// Clusters of members joined by contacts: a candidate pair (first[p], second[p]) is a contact
// when both are members and its overlap R_i + R_j - |r_j - r_i| >= -max_gap. The default
// max_gap = 0 is docs/measurements.md's definition (overlap >= 0: touching counts); a positive max_gap [m]
// also joins near-contacts, to measure how much the main mass depends on the definition.
Clusters contact_clusters(std::span<const double> x, std::span<const double> z,
                          std::span<const double> radius, std::span<const uint8_t> member,
                          std::span<const int32_t> first, std::span<const int32_t> second, double max_gap = 0);

// Clusters of members joined by intact bonds (bonded[p] == 1): the fragments. Every member is in
// exactly one cluster; a member with no intact bond is a cluster of its own (a fine fragment).
Clusters bond_clusters(std::span<const uint8_t> member, std::span<const int32_t> first,
                       std::span<const int32_t> second, std::span<const uint8_t> bonded);

}  // namespace talus
