// Fragment counts, the largest fragment and the fine fraction eps on a hand-made bond graph.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/fragments.hpp"

namespace talus {
namespace {

// Particle 0 (R = 1) alone; 1-2-3 (R = 0.5) a bonded chain; 4 (R = 0.5) alone; 5 a wall particle.
// Volumes in units of 4/3 pi: 1, 0.125 x 3, 0.125. Fine: 1 + 0.125 = 1.125 of 1.5: eps = 0.75.
TEST(Fragments, CountLargestAndFineFraction) {
  const std::vector<double> r{1.0, 0.5, 0.5, 0.5, 0.5, 0.5};
  const std::vector<uint8_t> member{1, 1, 1, 1, 1, 0};
  const std::vector<int32_t> first{1, 2, 0}, second{2, 3, 1};
  const std::vector<uint8_t> bonded{1, 1, 0};  // 0-1 was a bond and broke
  const Clusters f = bond_clusters(member, first, second, bonded);
  const FragmentStats st = fragment_stats(r, f);
  EXPECT_EQ(st.count, 3);
  EXPECT_EQ(st.largest, 3);
  EXPECT_DOUBLE_EQ(st.fine_fraction, 0.75);
  EXPECT_EQ(fragment_size_of(f), (std::vector<int32_t>{1, 3, 3, 3, 1, 0}));
}

TEST(Fragments, AllFineAndOneBlock) {
  const std::vector<double> r{0.4, 0.5, 0.6};
  const std::vector<uint8_t> member(3, 1);
  const std::vector<int32_t> first{0, 1}, second{1, 2};
  const FragmentStats fine = fragment_stats(r, bond_clusters(member, first, second, std::vector<uint8_t>{0, 0}));
  EXPECT_EQ(fine.count, 3);
  EXPECT_EQ(fine.largest, 1);
  EXPECT_DOUBLE_EQ(fine.fine_fraction, 1.0);
  const FragmentStats block = fragment_stats(r, bond_clusters(member, first, second, std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(block.count, 1);
  EXPECT_EQ(block.largest, 3);
  EXPECT_DOUBLE_EQ(block.fine_fraction, 0.0);
}

TEST(Fragments, SphereVolume) { EXPECT_NEAR(sphere_volume(0.5), 0.5235987755982988, 1e-15); }

}  // namespace
}  // namespace talus
