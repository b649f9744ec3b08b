// The force loop: parallel over pairs (grouped by bin), deterministic for any thread count.
// Each pair's force is computed once into per-pair arrays; each particle then gathers its
// pairs in a fixed order (no atomics, no thread-dependent reductions). Sums over the whole
// system (dissipation, broken bonds, max overlap) go through fixed-size blocks of pairs,
// so they too are independent of the number of threads.
#include <omp.h>

#include <algorithm>

#include "contact_law.hpp"
#include "simulation.hpp"

namespace talus {

namespace {
constexpr std::size_t kBlock = 2048;
}

void Simulation::compute_forces() {
  const double t0 = omp_get_wtime();
  const std::size_t np = pairs_.size(), n = p_.size();
  const std::size_t nblk = (np + kBlock - 1) / kBlock;
  pair_fx_.resize(np), pair_fz_.resize(np), pair_ft_.resize(np);
  blk_diss_.assign(nblk, 0.0), blk_broken_.assign(nblk, 0.0), blk_overlap_.assign(nblk, 0.0);
  blk_nbroke_.assign(nblk, 0);

  const ContactConstants c{params_.kn,          params_.kt(),         params_.gamma(), params_.friction,
                           params_.bond_force(), params_.bond_range(), params_.dt()};
  const int32_t* first = pairs_.first().data();
  const int32_t* second = pairs_.second().data();
  double* xi = pairs_.spring_mut().data();
  uint8_t* bonded = pairs_.bonded_mut().data();
  const double *x = p_.x.data(), *z = p_.z.data(), *vx = p_.vx.data(), *vz = p_.vz.data();
  const double *ux = p_.vx_pred.data(), *uz = p_.vz_pred.data();
  const double *w = p_.omega.data(), *r = p_.radius.data();
  double *pfx = pair_fx_.data(), *pfz = pair_fz_.data(), *pft = pair_ft_.data();
  const int32_t* inc_start = pairs_.inc_start().data();
  const int32_t* inc = pairs_.inc_pair().data();
  const double g = params_.gravity;

  auto pair_block = [&](std::size_t b) {
    double diss = 0, broken = 0, maxov = 0;
    int64_t nbroke = 0;
    const std::size_t end = std::min(np, (b + 1) * kBlock);
    for (std::size_t q = b * kBlock; q < end; ++q) {
      const int32_t i = first[q], j = second[q];
      const PairOutcome o = pair_interaction(c, x[j] - x[i], z[j] - z[i], vx[j] - vx[i], vz[j] - vz[i],
                                             ux[j] - ux[i], uz[j] - uz[i], r[i], r[j], w[i], w[j], xi[q], bonded[q]);
      pfx[q] = o.fx, pfz[q] = o.fz, pft[q] = o.ft;
      diss += o.dissipated, broken += o.broken;
      maxov = std::max(maxov, o.overlap);
      nbroke += o.broke;
    }
    blk_diss_[b] = diss, blk_broken_[b] = broken, blk_overlap_[b] = maxov, blk_nbroke_[b] = nbroke;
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
    p_.fx[k] = fx;
    p_.fz[k] = fz - p_.mass[k] * g;
    p_.torque[k] = -r[k] * ft;
  };
  // One thread: plain loops (an OpenMP team of one still pays for its barriers in futex calls).
  // Both paths do the same arithmetic in the same order.
  if (threads_ > 1) {
#pragma omp parallel num_threads(threads_)
    {
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < nblk; ++b) pair_block(b);
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < n; ++k) gather(k);
    }
  } else {
    for (std::size_t b = 0; b < nblk; ++b) pair_block(b);
    for (std::size_t k = 0; k < n; ++k) gather(k);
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
