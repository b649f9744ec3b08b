// The force loop, deterministic for any thread count: each particle's force is the sum of its
// pairs' forces in pair order, whichever thread computes them, with no atomics.
//
// Each pair is computed once (vectorised over a block of pairs) and its force applied to both
// particles (Newton's third law) in pair order. The list is in bin order (PairList::in_bin_order:
// `first` never decreases, `second` > `first`), so a particle k receives all its contributions as
// `second` before its own run of pairs as `first`; the run is summed in registers.
//
// Threads split the blocks of pairs into T contiguous ranges; thread t owns the particles
// [k_t, k_t+1), k_t being the `first` of its range's first pair. A pair of range t can reach a
// particle of range t+1 (its `second`, or both for a run of k_t+1 cut by the boundary) but no further,
// (checked with PairList::reach; fewer threads otherwise).
// Those contributions come before all of thread t+1's in pair order, so thread t first computes the
// pairs near its end and sums their parts for t+1's particles into a carry, in pair order; after one
// barrier, thread t+1 starts its particles' sums from that carry. The carry's pairs are computed on
// copies of their springs and bonds, which the main pass then takes over with the forces (computing
// them there would read particles of range t+1 while thread t+1 may be kicking them). Sums over the
// whole system (dissipation, broken bonds, max overlap) go through fixed blocks of pairs added in
// block order afterwards: also independent of the thread count.
#include <omp.h>

#include <algorithm>
#include <stdexcept>

#include "contact_law.hpp"
#include "simulation.hpp"

namespace talus {

namespace {
// Small enough that two or more threads get an even share of the blocks (13 blocks of 2048 for
// the standard scene left one thread 8 % more work), large enough for the vector loop.
constexpr std::size_t kBlock = 512;

// Pairs lo..end: a free function with __restrict arguments, so that the compiler sees that no
// store can change a pointer or another array, and vectorises the loop (AVX-512 gathers).
void pair_range(const ContactConstants c, const int32_t* __restrict first, const int32_t* __restrict second,
                const double* __restrict x, const double* __restrict z, const double* __restrict vx,
                const double* __restrict vz, const double* __restrict ux, const double* __restrict uz,
                const double* __restrict w, const double* __restrict r, double* __restrict xi,
                uint8_t* __restrict bonded, double* __restrict pfx, double* __restrict pfz, double* __restrict pft,
                double* __restrict pdiss, double* __restrict pbroken, double* __restrict pov, std::size_t lo,
                std::size_t end) {
  for (std::size_t q = lo; q < end; ++q) {
    const int32_t i = first[q], j = second[q];
    double spring = xi[q];  // locals, not references into the arrays: keeps the loop alias-free
    uint8_t bond = bonded[q];
    const PairOutcome o = pair_interaction(c, x[j] - x[i], z[j] - z[i], vx[j] - vx[i], vz[j] - vz[i], ux[j] - ux[i],
                                           uz[j] - uz[i], r[i], r[j], w[i], w[j], spring, bond);
    xi[q] = spring, bonded[q] = bond;
    pfx[q] = o.fx, pfz[q] = o.fz, pft[q] = o.ft;
    pdiss[q] = o.dissipated, pbroken[q] = o.broken, pov[q] = o.overlap;
  }
}
// The running state of a thread's pass over its pairs in order: the particle whose run of pairs as
// `first` is being summed in registers, and those sums.
struct Run {
  int32_t k;
  double fx, fz, ft;
};
struct BlockSums {
  double diss = 0, broken = 0, maxov = 0;
  int64_t nbroke = 0;
};
// Pairs lo..end in order: the block's sums, and each pair's force onto its two particles (on i along
// +, on j along -; the tangential force with + on both, for the torque -R ft). Pairs whose `first` is
// at or past k_hi belong to the next thread's carry, and their `second` too. A free function with
// __restrict arguments, so that the pointers stay in registers across the stores.
BlockSums scatter_range(const int32_t* __restrict first, const int32_t* __restrict second,
                        const double* __restrict pfx, const double* __restrict pfz, const double* __restrict pft,
                        const double* __restrict pdiss, const double* __restrict pbroken,
                        const double* __restrict pov, double* __restrict fx, double* __restrict fz,
                        double* __restrict ft, std::size_t lo, std::size_t end, int32_t k_hi, Run& run) {
  BlockSums s;
  Run r = run;
  for (std::size_t q = lo; q < end; ++q) {
    s.diss += pdiss[q], s.broken += pbroken[q];
    s.maxov = std::max(s.maxov, pov[q]);
    s.nbroke += pbroken[q] > 0.0;  // C * gap > 0 for a bond that broke (gap > R_c >= 0)
    const int32_t i = first[q], j = second[q];
    if (i >= k_hi) continue;  // a run of the next thread's particle cut by the boundary: in its carry
    if (i != r.k) {
      fx[r.k] = r.fx, fz[r.k] = r.fz, ft[r.k] = r.ft;
      r = Run{i, fx[i], fz[i], ft[i]};
    }
    r.fx += pfx[q], r.fz += pfz[q], r.ft += pft[q];
    if (j < k_hi) fx[j] -= pfx[q], fz[j] -= pfz[q], ft[j] += pft[q];
  }
  run = r;
  return s;
}

// The particles' part, once their pair sums are complete: gravity, the torque from the summed
// tangential force (-R ft, DESIGN section 2), and the second half kick of velocity Verlet (fused here
// to save a pass over the particles; h = 0 when there is none).
struct ParticleKick {
  const double *mass, *inv_m, *inv_i, *r;
  double *vx, *vz, *w;
  double h, g;
};
void finish_particles(const ParticleKick& k, double* __restrict fx, double* __restrict fz, double* __restrict tq,
                      int32_t lo, int32_t hi) {
  const double *__restrict mass = k.mass, *__restrict inv_m = k.inv_m, *__restrict inv_i = k.inv_i;
  const double* __restrict r = k.r;
  double *__restrict vx = k.vx, *__restrict vz = k.vz, *__restrict w = k.w;
  const double h = k.h, g = k.g;  // locals: read through `k`, the stores could alias them
  for (int32_t p = lo; p < hi; ++p) {
    fz[p] -= mass[p] * g;
    tq[p] = -r[p] * tq[p];
    vx[p] += h * fx[p] * inv_m[p];
    vz[p] += h * fz[p] * inv_m[p];
    w[p] += h * tq[p] * inv_i[p];
  }
}
}  // namespace

// How the force loop splits over the threads: pair ranges [qb[t], qb[t+1]) on block boundaries and
// the particles [kb[t], kb[t+1]) each thread owns. Returns the number of threads used: the most, up
// to threads_, for which no range's pairs reach beyond the next range's particles (1 when none is).
int Simulation::force_split(std::size_t nblk, std::vector<std::size_t>& qb, std::vector<int32_t>& kb) const {
  const std::size_t np = pairs_.size();
  const auto n = static_cast<int32_t>(p_.size());
  const int32_t* first = pairs_.first().data();
  const int32_t* reach = pairs_.reach().data();
  for (int t_n = static_cast<int>(std::min<std::size_t>(threads_, nblk)); t_n > 1; --t_n) {
    qb.assign(t_n + 1, np), kb.assign(t_n + 1, n);
    kb[0] = 0, qb[0] = 0;
    for (int t = 1; t < t_n; ++t) {
      qb[t] = (static_cast<std::size_t>(t) * nblk / t_n) * kBlock;
      kb[t] = first[qb[t]];
    }
    bool ok = true;
    for (int t = 0; t < t_n && ok; ++t) ok = kb[t] < kb[t + 1];
    for (int t = 0; t + 2 <= t_n && ok; ++t) ok = reach[qb[t + 1] - 1] < kb[t + 2];
    if (ok) return t_n;
  }
  qb = {0, np}, kb = {0, n};
  return 1;
}

void Simulation::compute_forces(bool kick) {
  const double t0 = omp_get_wtime();
  if (!pairs_.in_bin_order()) throw std::logic_error("internal error: the pair list is not in bin order");
  const std::size_t np = pairs_.size(), n = p_.size();
  const std::size_t nblk = (np + kBlock - 1) / kBlock;
  pair_fx_.resize(np), pair_fz_.resize(np), pair_ft_.resize(np);
  pair_diss_.resize(np), pair_broken_.resize(np), pair_overlap_.resize(np);
  blk_diss_.assign(nblk, 0.0), blk_broken_.assign(nblk, 0.0), blk_overlap_.assign(nblk, 0.0);
  blk_nbroke_.assign(nblk, 0);
  const int t_n = force_split(nblk, split_q_, split_k_);
  // carry width: how far past its range's end a thread's pairs reach, in particles
  std::size_t cw = 1;
  for (int t = 0; t + 1 < t_n; ++t)
    cw = std::max<std::size_t>(cw, pairs_.reach()[split_q_[t + 1] - 1] - split_k_[t + 1] + 1);
  if (t_n > 1) {
    for (auto* v : {&win_fx_, &win_fz_, &win_ft_, &win_diss_, &win_broken_, &win_ov_, &win_xi_}) v->resize(np);
    win_bond_.resize(np);
    carry_.assign(3 * cw * static_cast<std::size_t>(t_n - 1), 0.0);
  }

  const double kt = params_.kt();
  const ContactConstants c{params_.kn,          kt,           params_.gamma(), params_.friction, params_.bond_force(),
                           params_.bond_range(), params_.dt(), kt > 0.0 ? 1.0 / kt : 0.0};
  // __restrict: the arrays do not alias, so the compiler may keep values in registers.
  const int32_t* __restrict first = pairs_.first().data();
  const int32_t* __restrict second = pairs_.second().data();
  double* __restrict xi = pairs_.spring_mut().data();
  uint8_t* __restrict bonded = pairs_.bonded_mut().data();
  const double *__restrict x = p_.x.data(), *__restrict z = p_.z.data();
  const double *vx = p_.vx.data(), *vz = p_.vz.data();  // also kicked at the end: no __restrict
  const double *__restrict ux = p_.vx_pred.data(), *__restrict uz = p_.vz_pred.data();
  const double *w = p_.omega.data(), *__restrict r = p_.radius.data();
  double *__restrict pfx = pair_fx_.data(), *__restrict pfz = pair_fz_.data(), *__restrict pft = pair_ft_.data();
  double *__restrict pdiss = pair_diss_.data(), *__restrict pbroken = pair_broken_.data();
  double* __restrict pov = pair_overlap_.data();
  // Sums of the force, and of the tangential force for the torque, accumulate in the outputs.
  double *__restrict fx_out = p_.fx.data(), *__restrict fz_out = p_.fz.data(), *__restrict tq_out = p_.torque.data();
  double *__restrict b_diss = blk_diss_.data(), *__restrict b_broken = blk_broken_.data();
  double* __restrict b_ov = blk_overlap_.data();
  int64_t* __restrict b_nbroke = blk_nbroke_.data();
  const std::size_t* qb = split_q_.data();
  const int32_t* kb = split_k_.data();
  const int32_t* __restrict reach = pairs_.reach().data();
  const ParticleKick pk{p_.mass.data(), p_.inv_mass.data(), p_.inv_inertia.data(), r,     p_.vx.data(),
                        p_.vz.data(),   p_.omega.data(),    kick ? 0.5 * params_.dt() : 0.0, params_.gravity};

  split_c_.assign(t_n, 0);
  std::size_t* q_start = split_c_.data();  // where each thread's carry pass began (set before the barrier)
  auto copy_carried_pairs = [&](std::size_t lo, std::size_t end) {
    std::copy(win_xi_.begin() + lo, win_xi_.begin() + end, xi + lo);
    std::copy(win_bond_.begin() + lo, win_bond_.begin() + end, bonded + lo);
    std::copy(win_fx_.begin() + lo, win_fx_.begin() + end, pfx + lo);
    std::copy(win_fz_.begin() + lo, win_fz_.begin() + end, pfz + lo);
    std::copy(win_ft_.begin() + lo, win_ft_.begin() + end, pft + lo);
    std::copy(win_diss_.begin() + lo, win_diss_.begin() + end, pdiss + lo);
    std::copy(win_broken_.begin() + lo, win_broken_.begin() + end, pbroken + lo);
    std::copy(win_ov_.begin() + lo, win_ov_.begin() + end, pov + lo);
  };
  // Thread t < T-1, before the barrier: the pairs of its range that reach particles of range t+1.
  auto carry_pass = [&](int t) {
    const int32_t k_next = kb[t + 1];
    const std::size_t qe = qb[t + 1];
    // the first pair of the range that reaches the next range (reach is the running max of `second`)
    const std::size_t qa = static_cast<std::size_t>(std::lower_bound(reach + qb[t], reach + qe, k_next) - reach);
    q_start[t] = qa;
    double *__restrict wxi = win_xi_.data();
    uint8_t* __restrict wbond = win_bond_.data();
    std::copy(xi + qa, xi + qe, wxi + qa);  // computed on copies: the main pass updates the real ones
    std::copy(bonded + qa, bonded + qe, wbond + qa);
    double *__restrict wfx = win_fx_.data(), *__restrict wfz = win_fz_.data(), *__restrict wft = win_ft_.data();
    pair_range(c, first, second, x, z, vx, vz, ux, uz, w, r, wxi, wbond, wfx, wfz, wft, win_diss_.data(),
               win_broken_.data(), win_ov_.data(), qa, qe);
    double *__restrict cx = carry_.data() + 3 * cw * t, *__restrict cz = cx + cw, *__restrict ct = cz + cw;
    for (std::size_t q = qa; q < qe; ++q) {
      const int32_t i = first[q], j = second[q];
      if (i >= k_next) cx[i - k_next] += wfx[q], cz[i - k_next] += wfz[q], ct[i - k_next] += wft[q];
      if (j >= k_next) cx[j - k_next] -= wfx[q], cz[j - k_next] -= wfz[q], ct[j - k_next] += wft[q];
    }
  };
  // Thread t, after the barrier: its pairs, in order, and then its particles' gravity, torque and kick.
  auto main_pass = [&](int t) {
    const int32_t k_lo = kb[t], k_hi = kb[t + 1];
    std::fill(fx_out + k_lo, fx_out + k_hi, 0.0);
    std::fill(fz_out + k_lo, fz_out + k_hi, 0.0);
    std::fill(tq_out + k_lo, tq_out + k_hi, 0.0);
    if (t > 0) {
      const double *cx = carry_.data() + 3 * cw * (t - 1), *cz = cx + cw, *ct = cz + cw;
      const std::size_t m = std::min<std::size_t>(cw, static_cast<std::size_t>(k_hi - k_lo));
      std::copy(cx, cx + m, fx_out + k_lo), std::copy(cz, cz + m, fz_out + k_lo), std::copy(ct, ct + m, tq_out + k_lo);
    }
    const std::size_t q_carry = t + 1 < t_n ? q_start[t] : qb[t + 1];  // first pair of the carry pass
    Run run{k_lo, fx_out[k_lo], fz_out[k_lo], tq_out[k_lo]};
    for (std::size_t lo = qb[t]; lo < qb[t + 1]; lo += kBlock) {
      const std::size_t end = std::min(qb[t + 1], lo + kBlock), b = lo / kBlock;
      // 1. the pairs, with no branch and no reduction: vectorisable; the carry's pairs were computed
      // before the barrier and are copied (computing them again would read the next thread's
      // particles, whose velocities that thread may already be kicking)
      const std::size_t mid = std::clamp(q_carry, lo, end);
      pair_range(c, first, second, x, z, vx, vz, ux, uz, w, r, xi, bonded, pfx, pfz, pft, pdiss, pbroken, pov, lo,
                 mid);
      if (mid < end) copy_carried_pairs(mid, end);
      // 2. in pair order: the block's sums, and each force onto its two particles
      const BlockSums bs = scatter_range(first, second, pfx, pfz, pft, pdiss, pbroken, pov, fx_out, fz_out, tq_out,
                                         lo, end, k_hi, run);
      b_diss[b] = bs.diss, b_broken[b] = bs.broken, b_ov[b] = bs.maxov, b_nbroke[b] = bs.nbroke;
    }
    fx_out[run.k] = run.fx, fz_out[run.k] = run.fz, tq_out[run.k] = run.ft;
    finish_particles(pk, fx_out, fz_out, tq_out, k_lo, k_hi);
  };
  if (n > 0) {
    if (t_n > 1) {
#pragma omp parallel num_threads(t_n)
      {
        const int t = omp_get_thread_num();
        if (t + 1 < t_n) carry_pass(t);
#pragma omp barrier
        main_pass(t);
      }
    } else {
      main_pass(0);  // one thread: no OpenMP team (a team of one still pays for its barriers)
    }
  }
  ++timers_.force_calls;
  if (t_n > 1) ++timers_.force_calls_split;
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
