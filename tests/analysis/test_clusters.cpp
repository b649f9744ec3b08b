// Union-find and the contact / bond clusters on hand-made configurations with known answers.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "analysis/clusters.hpp"

namespace talus {
namespace {

TEST(UnionFind, UnitesAndCountsSizes) {
  UnionFind uf(6);
  EXPECT_TRUE(uf.unite(0, 1));
  EXPECT_TRUE(uf.unite(2, 3));
  EXPECT_TRUE(uf.unite(1, 3));
  EXPECT_FALSE(uf.unite(0, 2));  // already one set
  EXPECT_EQ(uf.find(0), uf.find(3));
  EXPECT_NE(uf.find(0), uf.find(4));
  EXPECT_EQ(uf.set_size(2), 4);
  EXPECT_EQ(uf.set_size(5), 1);
}

// Five unit-diameter particles on a line at x = 0, 1, 2, 3, 4 (R = 0.5): neighbours touch exactly
// (overlap 0, which counts as contact). Particle 2 is the bridge between {0, 1} and {3, 4}.
struct Line {
  std::vector<double> x{0, 1, 2, 3, 4}, z{0, 0, 0, 0, 0}, r{0.5, 0.5, 0.5, 0.5, 0.5};
  std::vector<int32_t> first{0, 1, 2, 3, 0}, second{1, 2, 3, 4, 4};  // (0, 4) is a far candidate
};

TEST(ContactClusters, TwoClustersWithoutTheBridge) {
  Line l;
  const std::vector<uint8_t> member{1, 1, 0, 1, 1};  // the bridge is not a member
  const Clusters c = contact_clusters(l.x, l.z, l.r, member, l.first, l.second);
  ASSERT_EQ(c.count(), 2u);
  EXPECT_EQ(c.label, (std::vector<int32_t>{0, 0, Clusters::kNone, 1, 1}));
  EXPECT_EQ(c.size, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(c.largest(), 0);  // a tie goes to the smaller label
}

TEST(ContactClusters, BridgeParticleJoinsThem) {
  Line l;
  const std::vector<uint8_t> member{1, 1, 1, 1, 1};
  const Clusters c = contact_clusters(l.x, l.z, l.r, member, l.first, l.second);
  ASSERT_EQ(c.count(), 1u);
  EXPECT_EQ(c.label, (std::vector<int32_t>{0, 0, 0, 0, 0}));
  EXPECT_EQ(c.size[0], 5);
}

TEST(ContactClusters, ASmallGapIsNoContact) {
  Line l;
  l.x[2] = 2.0 + 1e-9;  // a gap of 1e-9 m to particle 1
  l.x[3] = 3.0 + 2e-9;  // and to particle 2
  l.x[4] = 3.9;         // {3, 4} overlap by 0.1 m
  const std::vector<uint8_t> member{1, 1, 1, 1, 1};
  const Clusters c = contact_clusters(l.x, l.z, l.r, member, l.first, l.second);
  EXPECT_EQ(c.label, (std::vector<int32_t>{0, 0, 1, 2, 2}));
  EXPECT_EQ(c.size, (std::vector<int64_t>{2, 1, 2}));
}

TEST(ContactClusters, LabelsDoNotDependOnPairOrder) {
  // Clusters {4, 0} and {1, 3} and singleton {2}: labels follow each cluster's smallest index.
  const std::vector<double> x{0, 10, 20, 11, 1}, z(5, 0.0), r(5, 0.5);
  const std::vector<uint8_t> member(5, 1);
  std::vector<int32_t> f{1, 0}, s{3, 4};
  const Clusters a = contact_clusters(x, z, r, member, f, s);
  std::vector<int32_t> f2{0, 1}, s2{4, 3};
  const Clusters b = contact_clusters(x, z, r, member, f2, s2);
  EXPECT_EQ(a.label, (std::vector<int32_t>{0, 1, 2, 1, 0}));
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.size, (std::vector<int64_t>{2, 2, 1}));
}

TEST(ContactClusters, RejectsPairsOutOfRange) {
  const std::vector<double> x{0, 1}, z{0, 0}, r{0.5, 0.5};
  const std::vector<uint8_t> member{1, 1};
  const std::vector<int32_t> f{0}, s{2};
  EXPECT_THROW(contact_clusters(x, z, r, member, f, s), std::invalid_argument);
}

// A chain 0-1-2-3-4-5 of bonds; the bond in the middle (2-3) is cut.
TEST(BondClusters, ChainCutInTheMiddle) {
  const std::vector<int32_t> first{0, 1, 2, 3, 4}, second{1, 2, 3, 4, 5};
  const std::vector<uint8_t> member(6, 1);
  std::vector<uint8_t> bonded{1, 1, 1, 1, 1};
  Clusters whole = bond_clusters(member, first, second, bonded);
  ASSERT_EQ(whole.count(), 1u);
  EXPECT_EQ(whole.size[0], 6);

  bonded[2] = 0;
  const Clusters cut = bond_clusters(member, first, second, bonded);
  ASSERT_EQ(cut.count(), 2u);
  EXPECT_EQ(cut.label, (std::vector<int32_t>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(cut.size, (std::vector<int64_t>{3, 3}));
}

TEST(BondClusters, UnbondedParticlesAreFineFragmentsAndNonMembersAreOut) {
  // 0-1 bonded; 2 alone; 3 is a wall particle bonded (wrongly) to 2: it must not join or count.
  const std::vector<int32_t> first{0, 1, 2}, second{1, 2, 3};
  const std::vector<uint8_t> bonded{1, 0, 1};
  const std::vector<uint8_t> member{1, 1, 1, 0};
  const Clusters c = bond_clusters(member, first, second, bonded);
  EXPECT_EQ(c.label, (std::vector<int32_t>{0, 0, 1, Clusters::kNone}));
  EXPECT_EQ(c.size, (std::vector<int64_t>{2, 1}));
}

// A 10 000-particle packing (100 x 100 triangular lattice, spacing slightly below 2R so that neighbours
// touch, pairs within 1.2 x 2R as a Verlet list would hold) is one contact cluster. (The time of a pass on
// it: bench/cluster_pass.cpp.)
TEST(ContactClusters, ATouchingLatticeOfTenThousandIsOneCluster) {
  const int nx = 100, nz = 100;
  std::vector<double> x, z, r;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      x.push_back(i * 0.999 + (j % 2) * 0.4995);
      z.push_back(j * 0.999 * 0.8660254037844386);
      r.push_back(0.5);
    }
  const std::size_t n = x.size();
  std::vector<int32_t> first, second;
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nx; ++i) {
      const int k = j * nx + i;
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int jj = j + dj, ii = i + di;
          if (jj >= nz || ii < 0 || ii >= nx) continue;
          const int kk = jj * nx + ii;
          if (kk <= k) continue;
          const double dx = x[kk] - x[k], dz = z[kk] - z[k];
          if (dx * dx + dz * dz < 1.2 * 1.2) first.push_back(k), second.push_back(kk);
        }
    }
  const std::vector<uint8_t> member(n, 1);
  // The lattice is one contact cluster (every neighbour pair overlaps by 0.001).
  EXPECT_EQ(contact_clusters(x, z, r, member, first, second).count(), 1u);
}

}  // namespace
}  // namespace talus

namespace talus {
namespace {

// Near-contact variant: three grains on a line with gaps 0.05 and 0.3 (R = 0.5).
TEST(ContactClusters, MaxGapJoinsNearContactsOnly) {
  const std::vector<double> x{0, 1.05, 2.35}, z(3, 0.0), r(3, 0.5);
  const std::vector<uint8_t> member(3, 1);
  const std::vector<int32_t> f{0, 1}, s{1, 2};
  EXPECT_EQ(contact_clusters(x, z, r, member, f, s).count(), 3u);         // strict: no contact
  EXPECT_EQ(contact_clusters(x, z, r, member, f, s, 0.1).size, (std::vector<int64_t>{2, 1}));
  EXPECT_EQ(contact_clusters(x, z, r, member, f, s, 0.3 + 1e-12).count(), 1u);
  EXPECT_THROW(contact_clusters(x, z, r, member, f, s, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace talus
