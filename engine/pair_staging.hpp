// How the pair loop reads its particles. A pair needs eight values of each of its two particles
// (x, z, v, predicted v, ω, R). Read through the pair's indices, that is sixteen hardware gathers per
// eight pairs, which bounded the vectorised loop (docs/performance.md, "The pair loop"). Instead, each
// particle's eight values are packed into one 64-byte line once per step; a block of pairs is staged
// by loading whole lines and transposing them in registers (AVX-512: 8 x 8; AVX: two 4 x 4 per half
// line), and the pair law then runs on
// contiguous staged arrays. The staged values are copies and differences computed exactly as the
// law computed them before (r_j - r_i in IEEE double), so the results are the same bits.
#pragma once
#include <cstddef>
#include <cstdint>

#include "contact_law.hpp"
#include "packed_particle.hpp"

#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace talus {

constexpr std::size_t kStagePairs = 256;  // pairs staged at once: ten arrays of 2 KB, in L1 (measured best of 64-512)

struct PairStage {  // differences j - i, and the radii and spins of both
  alignas(64) double dx[kStagePairs], dz[kStagePairs], dvx[kStagePairs], dvz[kStagePairs];
  alignas(64) double dux[kStagePairs], duz[kStagePairs];
  alignas(64) double ri[kStagePairs], rj[kStagePairs], wi[kStagePairs], wj[kStagePairs];
};

// The law's results for one stage of pairs, at the stage's offsets: the forces the stepper adds to the
// pairs' particles and the values its block sums add, all in L1, never written per pair to memory.
struct StageOut {
  alignas(64) double fx[kStagePairs], fz[kStagePairs], ft[kStagePairs];
  alignas(64) double diss[kStagePairs], broken[kStagePairs], ov[kStagePairs];
};

// The functions below are compiled for the target flags of each file that includes this header
// (AVX-512, AVX or neither): internal linkage keeps the linker from merging copies built for
// different flags (tests/engine/staging compiles them three ways). The types above are the same
// whatever the flags.
namespace {

#ifdef __AVX512F__
// GCC 12's unpack intrinsics start from an "undefined" vector and warn about it (a known false alarm).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// 8 x 8 transpose: in[k] holds the eight values of particle k, out[v] value v of the eight particles.
inline void transpose8(const __m512d in[8], __m512d out[8]) {
  const __m512d t0 = _mm512_unpacklo_pd(in[0], in[1]), t1 = _mm512_unpackhi_pd(in[0], in[1]);
  const __m512d t2 = _mm512_unpacklo_pd(in[2], in[3]), t3 = _mm512_unpackhi_pd(in[2], in[3]);
  const __m512d t4 = _mm512_unpacklo_pd(in[4], in[5]), t5 = _mm512_unpackhi_pd(in[4], in[5]);
  const __m512d t6 = _mm512_unpacklo_pd(in[6], in[7]), t7 = _mm512_unpackhi_pd(in[6], in[7]);
  // t0 = [p0v0 p1v0 p0v2 p1v2 p0v4 p1v4 p0v6 p1v6], t1 the odd values; likewise t2..t7 for p2..p7
  const __m512i a = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), b = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512d s0 = _mm512_permutex2var_pd(t0, a, t2), s1 = _mm512_permutex2var_pd(t0, b, t2);
  const __m512d s2 = _mm512_permutex2var_pd(t1, a, t3), s3 = _mm512_permutex2var_pd(t1, b, t3);
  const __m512d s4 = _mm512_permutex2var_pd(t4, a, t6), s5 = _mm512_permutex2var_pd(t4, b, t6);
  const __m512d s6 = _mm512_permutex2var_pd(t5, a, t7), s7 = _mm512_permutex2var_pd(t5, b, t7);
  // s0 = [p0..p3 v0, p0..p3 v4], s4 = [p4..p7 v0, p4..p7 v4], ...
  const __m512i lo = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), hi = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  out[0] = _mm512_permutex2var_pd(s0, lo, s4), out[4] = _mm512_permutex2var_pd(s0, hi, s4);
  out[2] = _mm512_permutex2var_pd(s1, lo, s5), out[6] = _mm512_permutex2var_pd(s1, hi, s5);
  out[1] = _mm512_permutex2var_pd(s2, lo, s6), out[5] = _mm512_permutex2var_pd(s2, hi, s6);
  out[3] = _mm512_permutex2var_pd(s3, lo, s7), out[7] = _mm512_permutex2var_pd(s3, hi, s7);
}
#pragma GCC diagnostic pop
#elif defined(__AVX__)
// 4 x 4 transpose: in[k] holds four values of particle k, out[v] value v of the four particles.
inline void transpose4(const __m256d in[4], __m256d out[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(in[0], in[1]), t1 = _mm256_unpackhi_pd(in[0], in[1]);
  const __m256d t2 = _mm256_unpacklo_pd(in[2], in[3]), t3 = _mm256_unpackhi_pd(in[2], in[3]);
  // t0 = [p0v0 p1v0 p0v2 p1v2], t1 = [p0v1 p1v1 p0v3 p1v3]; t2, t3 likewise for p2, p3
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20), out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31), out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
#endif

// Stages pairs lo..end (at most kStagePairs) into `st`, at offsets 0..end-lo.
inline void stage_pairs(const PackedParticle* __restrict pk, const int32_t* __restrict first,
                        const int32_t* __restrict second, std::size_t lo, std::size_t end, PairStage& st) {
  std::size_t q = lo;
#ifdef __AVX512F__
  for (; q + 8 <= end; q += 8) {
    __m512d li[8], lj[8], vi[8], vj[8];
    for (int k = 0; k < 8; ++k) {
      li[k] = _mm512_load_pd(&pk[first[q + k]]);
      lj[k] = _mm512_load_pd(&pk[second[q + k]]);
    }
    transpose8(li, vi), transpose8(lj, vj);
    const std::size_t o = q - lo;
    _mm512_store_pd(st.dx + o, _mm512_sub_pd(vj[0], vi[0]));
    _mm512_store_pd(st.dz + o, _mm512_sub_pd(vj[1], vi[1]));
    _mm512_store_pd(st.dvx + o, _mm512_sub_pd(vj[2], vi[2]));
    _mm512_store_pd(st.dvz + o, _mm512_sub_pd(vj[3], vi[3]));
    _mm512_store_pd(st.dux + o, _mm512_sub_pd(vj[4], vi[4]));
    _mm512_store_pd(st.duz + o, _mm512_sub_pd(vj[5], vi[5]));
    _mm512_store_pd(st.wi + o, vi[6]), _mm512_store_pd(st.wj + o, vj[6]);
    _mm512_store_pd(st.ri + o, vi[7]), _mm512_store_pd(st.rj + o, vj[7]);
  }
#elif defined(__AVX__)
  for (; q + 4 <= end; q += 4) {
    __m256d ai[4], bi[4], aj[4], bj[4], vi[8], vj[8];  // a: x z vx vz, b: ux uz w r
    for (int k = 0; k < 4; ++k) {
      const double *pi = &pk[first[q + k]].x, *pj = &pk[second[q + k]].x;
      ai[k] = _mm256_load_pd(pi), bi[k] = _mm256_load_pd(pi + 4);
      aj[k] = _mm256_load_pd(pj), bj[k] = _mm256_load_pd(pj + 4);
    }
    transpose4(ai, vi), transpose4(bi, vi + 4), transpose4(aj, vj), transpose4(bj, vj + 4);
    const std::size_t o = q - lo;
    _mm256_store_pd(st.dx + o, _mm256_sub_pd(vj[0], vi[0]));
    _mm256_store_pd(st.dz + o, _mm256_sub_pd(vj[1], vi[1]));
    _mm256_store_pd(st.dvx + o, _mm256_sub_pd(vj[2], vi[2]));
    _mm256_store_pd(st.dvz + o, _mm256_sub_pd(vj[3], vi[3]));
    _mm256_store_pd(st.dux + o, _mm256_sub_pd(vj[4], vi[4]));
    _mm256_store_pd(st.duz + o, _mm256_sub_pd(vj[5], vi[5]));
    _mm256_store_pd(st.wi + o, vi[6]), _mm256_store_pd(st.wj + o, vj[6]);
    _mm256_store_pd(st.ri + o, vi[7]), _mm256_store_pd(st.rj + o, vj[7]);
  }
#endif
  for (; q < end; ++q) {  // the rest, and every pair on a machine without AVX
    const PackedParticle &a = pk[first[q]], &b = pk[second[q]];
    const std::size_t o = q - lo;
    st.dx[o] = b.x - a.x, st.dz[o] = b.z - a.z, st.dvx[o] = b.vx - a.vx, st.dvz[o] = b.vz - a.vz;
    st.dux[o] = b.ux - a.ux, st.duz[o] = b.uz - a.uz;
    st.wi[o] = a.w, st.wj[o] = b.w, st.ri[o] = a.r, st.rj[o] = b.r;
  }
}

// The pair law over pairs lo..end, read from their staged values (stage_pairs): a free
// function with __restrict arguments on contiguous arrays, so that the compiler vectorises it without
// gathers. The pair state (xi, bond; under the paper's law also the last tangential and dashpot forces, two
// values a pair in ftl) is read from one
// copy and written to another (the step's start stays readable by other threads, engine/stepper.hpp),
// through locals: keeps the loop alias-free. Each model choice is its own instance (no per-pair test); the
// default's is the loop every run before the choices ran.
template <TangentialLaw Law = TangentialLaw::Spring, FrictionCap Cap = FrictionCap::Contact>
inline void staged_law(const ContactConstants c, const PairStage& st, std::size_t lo, std::size_t end,
                       const double* __restrict xi_in, double* __restrict xi, const uint8_t* __restrict bonded_in,
                       uint8_t* __restrict bonded, double* __restrict pfx, double* __restrict pfz,
                       double* __restrict pft, double* __restrict pdiss, double* __restrict pbroken,
                       double* __restrict pov, const double* __restrict ftl_in = nullptr,
                       double* __restrict ftl = nullptr) {
  const double *__restrict dx = st.dx, *__restrict dz = st.dz, *__restrict dvx = st.dvx, *__restrict dvz = st.dvz;
  const double *__restrict dux = st.dux, *__restrict duz = st.duz, *__restrict ri = st.ri, *__restrict rj = st.rj;
  const double *__restrict wi = st.wi, *__restrict wj = st.wj;
  const std::size_t m = end - lo;
  xi_in += lo, xi += lo, bonded_in += lo, bonded += lo, pfx += lo, pfz += lo, pft += lo, pdiss += lo, pbroken += lo, pov += lo;
  if constexpr (Law == TangentialLaw::Paper) ftl_in += 2 * lo, ftl += 2 * lo;  // two values a pair
  for (std::size_t o = 0; o < m; ++o) {
    double spring = xi_in[o];
    double last[2] = {0.0, 0.0};
    if constexpr (Law == TangentialLaw::Paper) last[0] = ftl_in[2 * o], last[1] = ftl_in[2 * o + 1];
    uint8_t bond = bonded_in[o];
    const PairOutcome out = pair_law<Law, Cap>(c, dx[o], dz[o], dvx[o], dvz[o], dux[o], duz[o], ri[o], rj[o], wi[o],
                                               wj[o], spring, last, bond);
    xi[o] = spring, bonded[o] = bond;
    if constexpr (Law == TangentialLaw::Paper) ftl[2 * o] = last[0], ftl[2 * o + 1] = last[1];
    pfx[o] = out.fx, pfz[o] = out.fz, pft[o] = out.ft;
    pdiss[o] = out.dissipated, pbroken[o] = out.broken, pov[o] = out.overlap;
  }
}

}  // namespace
}  // namespace talus
