// The grain-size curve F(s) and Phi = A/A0 against values computed by hand.
// Convention (analysis/grain_size_phi.hpp): F is the step function "volume fraction with size <= s",
// A = integral of F d(ln s) over [1, N], A0 = ln N.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/grain_size_phi.hpp"

namespace talus {
namespace {

TEST(GrainSize, AllFineDepositHasPhiOne) {
  // 50 displaced singletons of mixed radii, N = 50: F(1) = 1, A = 1 * ln 50 = A0.
  std::vector<double> r;
  for (int i = 0; i < 50; ++i) r.push_back(0.425 + 0.003 * i);
  const std::vector<int32_t> s(50, 1);
  const std::vector<uint8_t> counted(50, 1);
  const GrainSize g = grain_size_curve(r, s, counted);
  EXPECT_EQ(g.s, (std::vector<double>{1.0}));
  EXPECT_EQ(g.F, (std::vector<double>{1.0}));
  EXPECT_DOUBLE_EQ(grain_size_area(g, 50), std::log(50.0));
  EXPECT_DOUBLE_EQ(fragmentation_degree(g, 50), 1.0);
}

TEST(GrainSize, OneBlockOfAllParticlesHasPhiZero) {
  // All N = 40 particles displaced in one fragment of size 40: F = 0 on [1, 40), the step to 1
  // sits at the upper end, so A = 0 and Phi = 0 exactly.
  const std::vector<double> r(40, 0.5);
  const std::vector<int32_t> s(40, 40);
  const std::vector<uint8_t> counted(40, 1);
  const GrainSize g = grain_size_curve(r, s, counted);
  EXPECT_EQ(g.s, (std::vector<double>{40.0}));
  EXPECT_DOUBLE_EQ(fragmentation_degree(g, 40), 0.0);
}

TEST(GrainSize, OneBlockAndAFewFines) {
  // N = 1000 equal particles, all displaced: a block of 990 and 10 singletons.
  // F(1) = 10/1000 = 0.01 on [1, 990), F = 1 on [990, 1000].
  // A = 0.01 ln 990 + 1 * ln(1000/990) = 0.0689770 + 0.0100503 = 0.0790274; A0 = ln 1000 = 6.9077553;
  // Phi = 0.0114404.
  const std::vector<double> r(1000, 0.5);
  std::vector<int32_t> s(1000, 990);
  for (int i = 0; i < 10; ++i) s[i * 100] = 1;
  const std::vector<uint8_t> counted(1000, 1);
  const GrainSize g = grain_size_curve(r, s, counted);
  ASSERT_EQ(g.s, (std::vector<double>{1.0, 990.0}));
  EXPECT_NEAR(g.F[0], 0.01, 1e-15);  // 10 of 1000 equal volumes, up to summation rounding
  EXPECT_DOUBLE_EQ(g.F[1], 1.0);
  EXPECT_NEAR(grain_size_area(g, 1000), 0.0790274, 1e-7);
  EXPECT_NEAR(fragmentation_degree(g, 1000), 0.0114404, 1e-7);
}

TEST(GrainSize, TwoSizesWeighedByVolumeAndOnlyDisplacedCount) {
  // N = 100 mobile particles. Counted (displaced):
  //   * one singleton of R = 1                              -> volume 1     (units of 4/3 pi)
  //   * 8 of the 10 particles of a fragment of size 10, R = 0.5 -> 8 x 0.125 = 1
  //     (its 2 other members were not displaced: they give s = 10 but no volume)
  // Not counted: 20 particles in fragments of size 3 and a 70-particle block, all not displaced.
  // F(1) = 1/2 on [1, 10), F = 1 on [10, 100].
  // A = 0.5 (ln 10 - ln 1) + 1 (ln 100 - ln 10) = 1.5 ln 10; A0 = ln 100 = 2 ln 10; Phi = 0.75.
  std::vector<double> r;
  std::vector<int32_t> s;
  std::vector<uint8_t> counted;
  r.push_back(1.0), s.push_back(1), counted.push_back(1);
  for (int i = 0; i < 10; ++i) r.push_back(0.5), s.push_back(10), counted.push_back(i < 8);
  for (int i = 0; i < 20; ++i) r.push_back(0.5), s.push_back(3), counted.push_back(0);
  for (int i = 0; i < 69; ++i) r.push_back(0.5), s.push_back(69), counted.push_back(0);
  ASSERT_EQ(r.size(), 100u);
  const GrainSize g = grain_size_curve(r, s, counted);
  EXPECT_EQ(g.s, (std::vector<double>{1.0, 10.0}));
  EXPECT_DOUBLE_EQ(g.F[0], 0.5);
  EXPECT_DOUBLE_EQ(g.F[1], 1.0);
  EXPECT_DOUBLE_EQ(grain_size_area(g, 100), 1.5 * std::log(10.0));
  EXPECT_DOUBLE_EQ(fragmentation_degree(g, 100), 0.75);
}

TEST(GrainSize, NoDisplacedParticleGivesNaN) {
  const std::vector<double> r(5, 0.5);
  const std::vector<int32_t> s(5, 5);
  const std::vector<uint8_t> counted(5, 0);
  const GrainSize g = grain_size_curve(r, s, counted);
  EXPECT_TRUE(g.s.empty());
  EXPECT_TRUE(std::isnan(fragmentation_degree(g, 5)));
}

TEST(GrainSize, SingleParticleIsAllFine) {
  const GrainSize g = grain_size_curve(std::vector<double>{0.5}, std::vector<int32_t>{1}, std::vector<uint8_t>{1});
  EXPECT_DOUBLE_EQ(fragmentation_degree(g, 1), 1.0);
}

TEST(GrainSize, RejectsSizesOutsideOneToN) {
  GrainSize g;
  g.s = {1, 200};
  g.F = {0.5, 1};
  EXPECT_THROW(fragmentation_degree(g, 100), std::invalid_argument);
  EXPECT_THROW(grain_size_curve(std::vector<double>{0.5}, std::vector<int32_t>{0}, std::vector<uint8_t>{1}),
               std::invalid_argument);
}

}  // namespace
}  // namespace talus
