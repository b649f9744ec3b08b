// The binned search for pairs within a gap agrees with the brute-force answer.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/near_pairs.hpp"

namespace talus {
namespace {

TEST(PairsWithinGap, MatchesBruteForceOnARandomCloud) {
  // 400 grains scattered in a 40 m x 20 m box by a tiny LCG (platform independent); one non-member.
  uint64_t st = 12345;
  auto u = [&] {
    st = st * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(st >> 11) * 0x1.0p-53;
  };
  const int n = 400;
  std::vector<double> x(n), z(n), r(n);
  std::vector<uint8_t> member(n, 1);
  for (int i = 0; i < n; ++i) x[i] = 40 * u(), z[i] = 20 * u(), r[i] = 0.425 + 0.15 * u();
  member[17] = 0;
  for (double gap : {0.0, 0.1, 0.6}) {
    const PairIndices got = pairs_within_gap(x, z, r, member, gap);
    std::vector<int32_t> f, s;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (member[i] && member[j] && std::sqrt((x[j] - x[i]) * (x[j] - x[i]) + (z[j] - z[i]) * (z[j] - z[i])) - r[i] - r[j] <= gap)
          f.push_back(i), s.push_back(j);
    EXPECT_EQ(got.first, f) << "gap " << gap;
    EXPECT_EQ(got.second, s) << "gap " << gap;
    EXPECT_GT(f.size(), 0u);
  }
}

TEST(PairsWithinGap, FewMembersAndBadInput) {
  const std::vector<double> x{0, 1}, z{0, 0}, r{0.5, 0.5};
  EXPECT_TRUE(pairs_within_gap(x, z, r, std::vector<uint8_t>{1, 0}, 0.0).first.empty());
  EXPECT_EQ(pairs_within_gap(x, z, r, std::vector<uint8_t>{1, 1}, 0.0).first.size(), 1u);  // touching
  EXPECT_THROW(pairs_within_gap(x, z, r, std::vector<uint8_t>{1, 1}, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace talus
