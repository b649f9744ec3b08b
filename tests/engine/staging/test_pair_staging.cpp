// The pair loop reads its particles through stage_pairs (engine/pair_staging.hpp), which has three
// paths chosen when compiling: AVX-512 (8 x 8 transposes), AVX (4 x 4 transposes) and scalar; the pair
// law then runs vectorised as wide as the target allows. This file is compiled three times
// (tests/engine/CMakeLists.txt), once per path, with the kernel's floating-point flags, and checks
// - that each path stages exactly, bit for bit, the differences and copies the pair law needs, for a
//   count of pairs that is not a multiple of the vector width, and pairs that share particles;
// - that the vectorised law gives, bit for bit, what the law gives one pair at a time (compiled without
//   vectorisation), over pairs in every case of the law: apart, touching, sticking, sliding, bonded,
//   breaking. This is what lets runs give the same bits whatever the vector width.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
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
  // TALUS_STAGING_PATH is what tests/engine/CMakeLists.txt asked for. Only a CPU without that vector
  // unit (the build is for the machine that builds it), or a CMAKE_CXX_FLAGS that removes it on purpose
  // (a -mno-avx... build, docs/performance.md), excuses a different path; a changed flag in the test's
  // own CMake lines does not.
  const std::string asked = TALUS_STAGING_PATH, got = compiled_path();
  if (TALUS_STAGING_FLAGS_NARROWED) GTEST_SKIP() << "CMAKE_CXX_FLAGS remove a vector unit: this binary compiles " << got;
  if (asked == "avx512" && !__builtin_cpu_supports("avx512f")) GTEST_SKIP() << "this CPU has no AVX-512";
  if (asked == "avx" && !__builtin_cpu_supports("avx")) GTEST_SKIP() << "this CPU has no AVX";
  EXPECT_EQ(asked, got);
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

namespace {
// The law one pair at a time, never vectorised: the reference the vector loop must match bit for bit.
// (This test checks that the vector loop gives the reference's bits, not that the loop is vectorised:
// that is -fopt-info-vec's, docs/notes/performance-log.md.)
__attribute__((noinline, optimize("no-tree-vectorize"))) void law_one_at_a_time(const ContactConstants& c, const PairStage& st,
                                                                        std::size_t m, double* xi, uint8_t* bonded,
                                                                        std::vector<PairOutcome>& out) {
#ifdef __clang__
#pragma clang loop vectorize(disable) interleave(disable)
#endif
  for (std::size_t o = 0; o < m; ++o)
    out[o] = pair_interaction(c, st.dx[o], st.dz[o], st.dvx[o], st.dvz[o], st.dux[o], st.duz[o], st.ri[o], st.rj[o],
                              st.wi[o], st.wj[o], xi[o], bonded[o]);
}
}  // namespace

TEST(PairLaw, VectorisedLoopGivesTheBitsOfOnePairAtATime) {
  // the paper's constants at R0 = 0.5 m (kn 1e10, kt = 2/7 kn, e = 0.45 damping, mu 0.6, a bond of C = 50 m0 g)
  const double kn = 1e10, kt = kn * 2.0 / 7.0;
  const ContactConstants c{kn, kt, 1.78e6, 0.6, 6.4e5, 0.05, 1.2e-5, 1.0 / kt};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const std::size_t m = kStagePairs - 3;  // not a multiple of 8 or 4: the loop's remainder too
  PairStage st;
  std::vector<double> xi_vec(m), xi_one(m);
  std::vector<uint8_t> b_vec(m), b_one(m);
  for (std::size_t o = 0; o < m; ++o) {
    const double ri = 0.5 * (1 + 0.2 * u(rng)), rj = 0.5 * (1 + 0.2 * u(rng));
    // gaps from an overlap of 2 % R0 to a separation past the bond range: apart, touching, breaking
    const double d = ri + rj + 0.01 * u(rng) + (o % 5 == 0 ? 0.08 * u01(rng) : 0.0), ang = 3.2 * u(rng);
    st.dx[o] = d * std::cos(ang), st.dz[o] = d * std::sin(ang);
    st.dvx[o] = u(rng), st.dvz[o] = u(rng), st.dux[o] = u(rng), st.duz[o] = u(rng);
    st.ri[o] = ri, st.rj[o] = rj, st.wi[o] = 4 * u(rng), st.wj[o] = 4 * u(rng);
    // springs from sticking to far past the Coulomb cap (sliding), of both signs; bonds on half the pairs
    xi_vec[o] = xi_one[o] = (o % 3 == 0 ? 0.05 : 1e-6) * u(rng);
    b_vec[o] = b_one[o] = o % 2;
  }
  std::vector<double> fx(m), fz(m), ft(m), diss(m), broken(m), ov(m);
  const std::vector<double> xi_in = xi_vec;  // the law reads one copy of the pair state and writes another
  const std::vector<uint8_t> b_in = b_vec;
  staged_law(c, st, 0, m, xi_in.data(), xi_vec.data(), b_in.data(), b_vec.data(), fx.data(), fz.data(), ft.data(), diss.data(), broken.data(),
             ov.data());
  std::vector<PairOutcome> one(m);
  law_one_at_a_time(c, st, m, xi_one.data(), b_one.data(), one);
  std::size_t touching = 0, sliding = 0, breaking = 0, held = 0;
  for (std::size_t o = 0; o < m; ++o) {
    const PairOutcome& r = one[o];
    touching += r.overlap > 0, breaking += r.broken > 0, held += b_one[o];
    // sliding: the tangential force sits at the Coulomb cap mu max(fn, 0), fn with its dashpot
    const double d = std::hypot(st.dx[o], st.dz[o]);
    const double fn = kn * r.overlap - c.gamma * (st.dux[o] * st.dx[o] + st.duz[o] * st.dz[o]) / d;
    const double cap = c.mu * std::max(fn, 0.0);
    sliding += r.overlap > 0 && cap > 0 && std::fabs(std::fabs(r.ft) - cap) <= 1e-9 * cap;
    ASSERT_TRUE(same_bits(fx[o], r.fx) && same_bits(fz[o], r.fz) && same_bits(ft[o], r.ft)) << "pair " << o;
    ASSERT_TRUE(same_bits(diss[o], r.dissipated) && same_bits(broken[o], r.broken) && same_bits(ov[o], r.overlap))
        << "pair " << o;
    ASSERT_TRUE(same_bits(xi_vec[o], xi_one[o]) && b_vec[o] == b_one[o]) << "pair " << o;
  }
  // every case of the law was exercised
  EXPECT_GT(touching, m / 5);
  EXPECT_GT(touching, 0u + sliding);
  EXPECT_GT(sliding, 5u);
  EXPECT_GT(breaking, 5u);
  EXPECT_GT(held, 5u);
}

namespace {
template <TangentialLaw L, FrictionCap C>
__attribute__((noinline, optimize("no-tree-vectorize"))) void variant_one_at_a_time(const ContactConstants& c,
                                                                                    const PairStage& st, std::size_t m,
                                                                                    double* xi, double* last,
                                                                                    uint8_t* bonded,
                                                                                    std::vector<PairOutcome>& out) {
#ifdef __clang__
#pragma clang loop vectorize(disable) interleave(disable)
#endif
  for (std::size_t o = 0; o < m; ++o)
    out[o] = pair_law<L, C>(c, st.dx[o], st.dz[o], st.dvx[o], st.dvz[o], st.dux[o], st.duz[o], st.ri[o], st.rj[o],
                            st.wi[o], st.wj[o], xi[o], last + 2 * o, bonded[o]);
}

// Each model choice's instance (docs/physics.md, "Model choices") against itself one pair at a time.
template <TangentialLaw L, FrictionCap C>
void expect_variant_bits() {
  const double kn = 1e10, kt = kn * 2.0 / 7.0;
  const ContactConstants c{kn, kt, 1.78e6, 0.6, 6.4e5, 0.05, 1.2e-5, 1.0 / kt};
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const std::size_t m = kStagePairs - 3;
  PairStage st;
  std::vector<double> xi_one(m), last_one(2 * m);
  std::vector<uint8_t> b_one(m);
  for (std::size_t o = 0; o < m; ++o) {
    const double ri = 0.5 * (1 + 0.2 * u(rng)), rj = 0.5 * (1 + 0.2 * u(rng));
    const double d = ri + rj + 0.01 * u(rng) + (o % 5 == 0 ? 0.08 * u01(rng) : 0.0), ang = 3.2 * u(rng);
    st.dx[o] = d * std::cos(ang), st.dz[o] = d * std::sin(ang);
    st.dvx[o] = u(rng), st.dvz[o] = u(rng), st.dux[o] = u(rng), st.duz[o] = u(rng);
    st.ri[o] = ri, st.rj[o] = rj, st.wi[o] = 4 * u(rng), st.wj[o] = 4 * u(rng);
    // the paper's law reads xi as a slip length (>= 0); the spring as a signed spring
    xi_one[o] = (o % 3 == 0 ? 0.05 : 1e-6) * (L == TangentialLaw::Paper ? u01(rng) : u(rng));
    last_one[2 * o] = 1e5 * u(rng), last_one[2 * o + 1] = 1e4 * u(rng);
    b_one[o] = o % 2;
  }
  st.dvx[7] = st.dvz[7] = st.wi[7] = st.wj[7] = 0.0;  // a pair with no slip at all
  const std::vector<double> xi_in = xi_one, last_in = last_one;
  const std::vector<uint8_t> b_in = b_one;
  std::vector<double> xi_vec(m), last_vec(2 * m), fx(m), fz(m), ft(m), diss(m), broken(m), ov(m);
  std::vector<uint8_t> b_vec(m);
  staged_law<L, C>(c, st, 0, m, xi_in.data(), xi_vec.data(), b_in.data(), b_vec.data(), fx.data(), fz.data(), ft.data(),
                   diss.data(), broken.data(), ov.data(), last_in.data(), last_vec.data());
  std::vector<PairOutcome> one(m);
  variant_one_at_a_time<L, C>(c, st, m, xi_one.data(), last_one.data(), b_one.data(), one);
  for (std::size_t o = 0; o < m; ++o) {
    const PairOutcome& r = one[o];
    ASSERT_TRUE(same_bits(fx[o], r.fx) && same_bits(fz[o], r.fz) && same_bits(ft[o], r.ft)) << "pair " << o;
    ASSERT_TRUE(same_bits(diss[o], r.dissipated) && same_bits(broken[o], r.broken) && same_bits(ov[o], r.overlap))
        << "pair " << o;
    ASSERT_TRUE(same_bits(xi_vec[o], xi_one[o]) && b_vec[o] == b_one[o]) << "pair " << o;
    if (L == TangentialLaw::Paper) {  // braces: ASSERT_TRUE expands to an if of its own
      ASSERT_TRUE(same_bits(last_vec[2 * o], last_one[2 * o]) && same_bits(last_vec[2 * o + 1], last_one[2 * o + 1]))
          << "pair " << o;
    }
  }
}
}  // namespace

TEST(PairLaw, EveryModelChoiceGivesTheBitsOfOnePairAtATime) {
  expect_variant_bits<TangentialLaw::Spring, FrictionCap::Net>();
  expect_variant_bits<TangentialLaw::Paper, FrictionCap::Contact>();
  expect_variant_bits<TangentialLaw::Paper, FrictionCap::Net>();
}
