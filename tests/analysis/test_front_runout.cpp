// The main mass, its front, the runout and the deposit height on hand-made configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/front_runout.hpp"

namespace talus {
namespace {

// A chain of five touching mobile particles (R = 0.5 at x = 0.5 .. 4.5, on the floor z = 0.5) and
// one detached particle far ahead at x = 10.5 (it bounced away): the front is the chain's, 5.0.
TEST(Front, IgnoresADetachedParticleAheadOfTheMainMass) {
  const std::vector<double> x{0.5, 1.5, 2.5, 3.5, 4.5, 10.5}, r(6, 0.5), z(6, 0.5);
  const std::vector<uint8_t> member(6, 1);
  const std::vector<int32_t> first{0, 1, 2, 3, 4}, second{1, 2, 3, 4, 5};
  const Clusters c = contact_clusters(x, z, r, member, first, second);
  const MainMass m = main_mass(x, r, c);
  EXPECT_EQ(m.label, 0);
  EXPECT_EQ(m.size, 5);
  EXPECT_DOUBLE_EQ(m.front, 5.0);  // not 11.0
}

// Two groups of mobile particles, {0, 1, 2} (front 3.0) and {3, 4} further right (front 9.0), both
// resting on floor particles 5..9 that touch each other and both groups. Were the floor a member,
// everything would be one cluster and the front 9.0 (or the floor's end, 10.0); walls and floor
// take no part, so the main mass is the larger group of three and the front is 3.0.
TEST(Front, WallAndFloorParticlesAreExcluded) {
  const std::vector<double> x{0.5, 1.5, 2.5, 7.5, 8.5, /*floor*/ 1.0, 3.0, 5.0, 7.0, 9.0};
  const std::vector<double> z{0.5, 0.5, 0.5, 0.5, 0.5, -0.5, -0.5, -0.5, -0.5, -0.5};
  const std::vector<double> r(10, 0.5);
  std::vector<double> rr = r;
  for (int k = 5; k < 10; ++k) rr[k] = 1.0;  // floor spheres of radius 1 touching each other
  const std::vector<uint8_t> mobile{1, 1, 1, 1, 1, 0, 0, 0, 0, 0};
  const std::vector<uint8_t> everyone(10, 1);
  std::vector<int32_t> first{0, 1, 3, 5, 6, 7, 8, 0, 2, 3, 4}, second{1, 2, 4, 6, 7, 8, 9, 5, 6, 8, 9};
  // floor contacts: |(1.0,-0.5)-(0.5,0.5)| = 1.118 < 1.5, so particle 0 rests on floor 5, etc.
  const Clusters with_floor = contact_clusters(x, z, rr, everyone, first, second);
  EXPECT_EQ(with_floor.count(), 1u);  // the check that the floor would indeed join them
  const Clusters c = contact_clusters(x, z, rr, mobile, first, second);
  ASSERT_EQ(c.count(), 2u);
  const MainMass m = main_mass(x, rr, c);
  EXPECT_EQ(m.size, 3);
  EXPECT_DOUBLE_EQ(m.front, 3.0);
}

// Two pairs of touching grains, {0, 1} (front 2.0) and {2, 3} (front 11.0): a tie. Without keys the
// smaller label wins; with permanent ids as keys, the pair holding id 0 (here slot 3) wins.
TEST(Front, TieForTheMainMassGoesToTheSmallestPermanentId) {
  const std::vector<double> x{0.5, 1.5, 9.5, 10.5}, z(4, 0.5), r(4, 0.5);
  const std::vector<uint8_t> member(4, 1);
  const std::vector<int32_t> f{0, 2}, s{1, 3};
  const Clusters c = contact_clusters(x, z, r, member, f, s);
  EXPECT_DOUBLE_EQ(main_mass(x, r, c).front, 2.0);
  const std::vector<int32_t> ids{5, 7, 6, 0};
  const MainMass m = main_mass(x, r, c, ids);
  EXPECT_EQ(m.label, 1);
  EXPECT_DOUBLE_EQ(m.front, 11.0);
}

TEST(Front, NoMobileParticleGivesNaN) {
  const std::vector<double> x{1}, z{1}, r{0.5};
  const std::vector<uint8_t> member{0};
  const Clusters c = contact_clusters(x, z, r, member, {}, {});
  const MainMass m = main_mass(x, r, c);
  EXPECT_EQ(m.label, Clusters::kNone);
  EXPECT_TRUE(std::isnan(m.front));
}

TEST(DepositHeight, TallestMobileTopAboveTheFloor) {
  // A wall particle sticks up to 10.5; the highest mobile top is 2.0 + 0.6 = 2.6.
  const std::vector<double> z{0.5, 2.0, 1.2, 10.0}, r{0.5, 0.6, 0.55, 0.5};
  const std::vector<uint8_t> mobile{1, 1, 1, 0};
  EXPECT_DOUBLE_EQ(deposit_height(z, r, mobile), 2.6);
}

TEST(Runout, NormalisedByTheInitialWidth) {
  EXPECT_DOUBLE_EQ(normalised_runout(30.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(normalised_runout(10.0, 10.0), 0.0);
  EXPECT_THROW(normalised_runout(1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace talus
