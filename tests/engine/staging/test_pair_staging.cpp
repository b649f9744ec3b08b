// The pair loop reads its particles through stage_pairs (engine/pair_staging.hpp), which has three
// paths chosen when compiling: AVX-512 (8 x 8 transposes), AVX (4 x 4 transposes) and scalar. This file
// is compiled three times (tests/engine/CMakeLists.txt), once per path, and checks that each stages
// exactly, bit for bit, the differences and copies the pair law needs, for a count of pairs that is
// not a multiple of the vector width, and for pairs that share particles or come in any order.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "engine/pair_staging.hpp"

using namespace talus;

namespace {
const char* compiled_path() {
#if defined(__AVX512F__)
  return "avx512";
#elif defined(__AVX__)
  return "avx";
#else
  return "scalar";
#endif
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(PairStaging, ThisBinaryCompilesThePathItIsNamedFor) {
  // TALUS_STAGING_PATH is what CMake asked for; a machine without that vector unit compiles less.
  const std::string asked = TALUS_STAGING_PATH, got = compiled_path();
  if (asked != got) GTEST_SKIP() << "asked for the " << asked << " path, this machine compiles the " << got << " path";
  SUCCEED() << got;
}

TEST(PairStaging, StagesEveryPairBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PackedParticle> pk(97);
  for (auto& p : pk) p = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), 0.5 + 0.1 * u(rng)};
  pk[3].x = -0.0;  // a signed zero must stay one
  std::uniform_int_distribution<int32_t> pick(0, static_cast<int32_t>(pk.size()) - 1);
  const std::size_t np = 2 * kStagePairs + 13;  // three stages, the last not a multiple of 8 or 4
  std::vector<int32_t> first(np), second(np);
  for (std::size_t q = 0; q < np; ++q) first[q] = pick(rng), second[q] = pick(rng);

  PairStage st;
  for (std::size_t lo = 0; lo < np; lo += kStagePairs) {
    const std::size_t end = std::min(np, lo + kStagePairs);
    std::memset(&st, 0xff, sizeof st);  // NaN everywhere: a slot left unwritten cannot pass
    stage_pairs(pk.data(), first.data(), second.data(), lo, end, st);
    for (std::size_t q = lo; q < end; ++q) {
      const PackedParticle &a = pk[first[q]], &b = pk[second[q]];
      const std::size_t o = q - lo;
      ASSERT_TRUE(same_bits(st.dx[o], b.x - a.x)) << "pair " << q << " (" << compiled_path() << ")";
      ASSERT_TRUE(same_bits(st.dz[o], b.z - a.z)) << "pair " << q;
      ASSERT_TRUE(same_bits(st.dvx[o], b.vx - a.vx)) << "pair " << q;
      ASSERT_TRUE(same_bits(st.dvz[o], b.vz - a.vz)) << "pair " << q;
      ASSERT_TRUE(same_bits(st.dux[o], b.ux - a.ux)) << "pair " << q;
      ASSERT_TRUE(same_bits(st.duz[o], b.uz - a.uz)) << "pair " << q;
      ASSERT_TRUE(same_bits(st.wi[o], a.w) && same_bits(st.wj[o], b.w)) << "pair " << q;
      ASSERT_TRUE(same_bits(st.ri[o], a.r) && same_bits(st.rj[o], b.r)) << "pair " << q;
    }
  }
}
