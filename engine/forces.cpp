// The force loop: parallel over pairs (grouped by bin), deterministic for any thread count and any
// split of the work between threads. Each pair's force is computed once into per-pair arrays, from
// particle values staged in blocks (engine/pair_staging.hpp); each particle then gathers its pairs in
// a fixed order (no atomics, no thread-dependent reductions). Sums over the whole system
// (dissipation, broken bonds, max overlap) go through fixed-size blocks of pairs, so they too are
// independent of the threads. The threads' shares follow their speeds (engine/load_balance.hpp).
#include <omp.h>

#include <algorithm>

#include "contact_law.hpp"
#include "pair_staging.hpp"
#include "simulation.hpp"

namespace talus {

namespace {
// Small enough that the threads' shares of the blocks can follow their speeds closely (the standard
// scene has 49 blocks), large enough for the vector loop.
constexpr std::size_t kBlock = 512;
}  // namespace

void Simulation::compute_forces(bool kick, bool packed) {
  const double t0 = omp_get_wtime();
  const std::size_t np = pairs_.size(), n = p_.size();
  const std::size_t nblk = (np + kBlock - 1) / kBlock;
  pair_fx_.resize(np), pair_fz_.resize(np), pair_ft_.resize(np);
  pair_diss_.resize(np), pair_broken_.resize(np), pair_overlap_.resize(np);
  blk_diss_.assign(nblk, 0.0), blk_broken_.assign(nblk, 0.0), blk_overlap_.assign(nblk, 0.0);
  blk_nbroke_.assign(nblk, 0);

  const double kt = params_.kt();
  const ContactConstants c{params_.kn,          kt,           params_.gamma(), params_.friction, params_.bond_force(),
                           params_.bond_range(), params_.dt(), kt > 0.0 ? 1.0 / kt : 0.0};
  // __restrict: the arrays do not alias, so the compiler may keep values in registers.
  const int32_t* __restrict first = pairs_.first().data();
  const int32_t* __restrict second = pairs_.second().data();
  double* __restrict xi = pairs_.spring_mut().data();
  uint8_t* __restrict bonded = pairs_.bonded_mut().data();
  const double *__restrict x = p_.x.data(), *__restrict z = p_.z.data();
  const double *vx = p_.vx.data(), *vz = p_.vz.data();  // also kicked in the gather: no __restrict
  const double *__restrict ux = p_.vx_pred.data(), *__restrict uz = p_.vz_pred.data();
  const double *w = p_.omega.data(), *__restrict r = p_.radius.data();
  double *__restrict pfx = pair_fx_.data(), *__restrict pfz = pair_fz_.data(), *__restrict pft = pair_ft_.data();
  double *__restrict pdiss = pair_diss_.data(), *__restrict pbroken = pair_broken_.data();
  double* __restrict pov = pair_overlap_.data();
  const int32_t* __restrict inc_start = pairs_.inc_start().data();
  const int32_t* __restrict inc = pairs_.inc_pair().data();
  double *__restrict fx_out = p_.fx.data(), *__restrict fz_out = p_.fz.data(), *__restrict tq_out = p_.torque.data();
  const double* __restrict mass = p_.mass.data();
  const double *__restrict inv_m = p_.inv_mass.data(), *__restrict inv_i = p_.inv_inertia.data();
  double *vx_mut = p_.vx.data(), *vz_mut = p_.vz.data(), *w_mut = p_.omega.data();
  const double h = kick ? 0.5 * params_.dt() : 0.0;
  double *__restrict b_diss = blk_diss_.data(), *__restrict b_broken = blk_broken_.data();
  double* __restrict b_ov = blk_overlap_.data();
  int64_t* __restrict b_nbroke = blk_nbroke_.data();
  const double g = params_.gravity;

  packed_.resize(n);  // a no-op when the first half kick packed
  PackedParticle* __restrict pk = packed_.data();
  auto pack = [&](std::size_t lo, std::size_t end) {
    for (std::size_t k = lo; k < end; ++k) pk[k] = {x[k], z[k], vx[k], vz[k], ux[k], uz[k], w[k], r[k]};
  };
  auto pair_block = [&](std::size_t b) {
    const std::size_t lo = b * kBlock, end = std::min(np, (b + 1) * kBlock);
    // 1. the pairs, staged, with no branch and no reduction: vectorisable
    PairStage st;
    for (std::size_t s0 = lo; s0 < end; s0 += kStagePairs) {
      const std::size_t s1 = std::min(end, s0 + kStagePairs);
      stage_pairs(pk, first, second, s0, s1, st);
      staged_law(c, st, s0, s1, xi, bonded, pfx, pfz, pft, pdiss, pbroken, pov);
    }
    // 2. the block's sums, in pair order
    double diss = 0, broken = 0, maxov = 0;
    int64_t nbroke = 0;
    for (std::size_t q = lo; q < end; ++q) {
      diss += pdiss[q], broken += pbroken[q];
      maxov = std::max(maxov, pov[q]);
      nbroke += pbroken[q] > 0.0;  // C * gap > 0 for a bond that broke (gap > R_c >= 0)
    }
    b_diss[b] = diss, b_broken[b] = broken, b_ov[b] = maxov, b_nbroke[b] = nbroke;
  };
  auto gather = [&](std::size_t k) {
    double fx = 0, fz = 0, ft = 0;
    for (int32_t e = inc_start[k]; e < inc_start[k + 1]; ++e) {
      const int32_t q = inc[e] >> 1;
      if (inc[e] & 1)
        fx -= pfx[q], fz -= pfz[q];
      else
        fx += pfx[q], fz += pfz[q];
      ft += pft[q];
    }
    fz -= mass[k] * g;
    const double tq = -r[k] * ft;
    fx_out[k] = fx, fz_out[k] = fz, tq_out[k] = tq;
    // the second half kick of velocity Verlet, fused here to save a pass over the particles
    vx_mut[k] += h * fx * inv_m[k];
    vz_mut[k] += h * fz * inv_m[k];
    w_mut[k] += h * tq * inv_i[k];
  };
  // One thread: plain loops (an OpenMP team of one still pays for its barriers in futex calls).
  // Both paths do the same arithmetic in the same order.
  auto on_one_thread = [&] {
    PhaseTimes& ph = timers_.thread[0];
    const double a0 = omp_get_wtime();
    if (!packed) pack(0, n);
    const double a1 = omp_get_wtime();
    for (std::size_t b = 0; b < nblk; ++b) pair_block(b);
    const double a2 = omp_get_wtime();
    for (std::size_t k = 0; k < n; ++k) gather(k);
    ph.pack += a1 - a0, ph.pairs += a2 - a1, ph.gather += omp_get_wtime() - a2;
  };
  // Several: each thread packs its particles (unless the first half kick did); after a barrier, its
  // share of the blocks (the shares follow the threads' measured speeds); after another, it gathers the
  // particles whose pairs those blocks hold (the list is grouped by the bin of `first`), so that a thread
  // mostly reads forces from its own cache; the next step's first half kick keeps the same particles.
  if (threads_ > 1) {
    split_k_.assign(threads_ + 1, static_cast<int32_t>(n));
    split_k_[0] = 0;
    for (int t = 1; t < threads_; ++t) {
      const std::size_t q = balance_.begin(t, nblk) * kBlock;
      split_k_[t] = std::max(split_k_[t - 1], q < np ? first[q] : static_cast<int32_t>(n));
    }
    const int32_t* kb = split_k_.data();
#pragma omp parallel num_threads(threads_)
    {
      const int t = omp_get_thread_num();
      if (omp_get_num_threads() == threads_) {
        PhaseTimes& ph = timers_.thread[t];
        double packing = 0;
        if (!packed) {  // the same for every thread: all meet this barrier or none
          const double a0 = omp_get_wtime();
          pack(kb[t], kb[t + 1]);  // the particles it kicked: in its cache
          packing = omp_get_wtime() - a0;
#pragma omp barrier
        }
        const double a = omp_get_wtime();
        const std::size_t b_lo = balance_.begin(t, nblk), b_hi = balance_.begin(t + 1, nblk);
        for (std::size_t b = b_lo; b < b_hi; ++b) pair_block(b);
        const double m = omp_get_wtime();
#pragma omp barrier
        const double c = omp_get_wtime();
        for (int32_t k = kb[t]; k < kb[t + 1]; ++k) gather(k);
        const double e = omp_get_wtime();
        // the thread's work, without its waits at the barriers
        balance_.note(t, packing + (m - a) + (e - c));
        ph.pack += packing, ph.pairs += m - a, ph.wait += c - m, ph.gather += e - c;
      } else if (t == 0) {  // a smaller team than asked (OMP_DYNAMIC, OMP_THREAD_LIMIT): all of it here
        on_one_thread();
      }
    }
    balance_.end_step();
  } else {
    on_one_thread();
  }
  double maxov = 0;
  for (std::size_t b = 0; b < nblk; ++b) {
    e_dissipated_ += blk_diss_[b];
    e_broken_ += blk_broken_[b];
    bonds_broken_ += blk_nbroke_[b];
    if (blk_nbroke_[b]) last_break_ = time_;
    maxov = std::max(maxov, blk_overlap_[b]);
  }
  max_overlap_step_ = maxov;
  forces_valid_ = true;
  timers_.force += omp_get_wtime() - t0;
}

}  // namespace talus
