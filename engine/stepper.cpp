// Runs of steps in one parallel region (see stepper.hpp for the step and why the state is committed
// a step late). Deterministic for any thread count and any split: every per-pair value comes from the
// same law on the same inputs, every particle sums its pairs in pair order, and the sums over the
// system go block by block in block order, on one thread.
#include "stepper.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <strings.h>
#include <limits>
#include <stdexcept>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TALUS_PAUSE() _mm_pause()
#else
#define TALUS_PAUSE() ((void)0)
#endif

#include "pair_staging.hpp"
#include "verlet.hpp"

namespace talus {

namespace {
double bits_to_double(uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

// GCC's vector extension for the sums: eight doubles (one AVX-512 register or two AVX2 ones) for a block's
// lanes, four for a particle's force sum. Loaded from and stored to the plain structs of
// engine/step_buffers.hpp with memcpy (one vector move each).
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));
typedef double Force4 __attribute__((vector_size(4 * sizeof(double))));
inline Lanes load_lanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store_lanes(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline void add_force(ForceSum& s, Force4 f) {
  Force4 v;
  std::memcpy(&v, &s, sizeof v);
  v += f;
  std::memcpy(&s, &v, sizeof v);
}
}  // namespace

Stepper::Stepper(int threads) { set_threads(threads); }

void Stepper::set_threads(int threads) {
  threads_ = std::max(1, threads);
  balance_.reset(threads_);
}

void Stepper::begin(const StepView& v) {
  v_ = v;
  p_ = v.particles, pl_ = v.pairs;
  const Params& p = *v.params;
  const double kt = p.kt();
  c_ = {p.kn, kt, p.gamma(), p.friction, p.bond_force(), p.bond_range(), p.dt(), kt > 0.0 ? 1.0 / kt : 0.0};
  law_ = v.law, cap_ = v.cap;
  dt_ = p.dt(), h_ = 0.5 * p.dt();
  done_ = 0, final_cur_ = 0, kick0_ = 0, aborted_ = false, error_ = nullptr;
}

double Stepper::pair_overlap(const Particles& p, const PairList& l, std::size_t q) {
  const int32_t i = l.first()[q], j = l.second()[q];
  const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];  // the law's arithmetic (engine/contact_law.hpp)
  const double d2 = dx * dx + dz * dz, rsum = p.radius[i] + p.radius[j];
  return d2 < rsum * rsum ? -(std::sqrt(d2) - rsum) : 0.0;
}

void Stepper::rebuild_pairs(const StepView& v) {
  const double t0 = profile_ ? omp_get_wtime() : 0.0;
  PairList& pl = *v.pairs;
  pl.rebuild(*v.particles, v.range, v.params->skin_length(), /*reorder=*/true);
  int64_t after = 0;
  for (uint8_t b : pl.bonded()) after += b;
  // A bond is at most R_c apart, and no particle moved more than half the skin since the
  // last rebuild, so no intact bond can be missing from the new list.
  if (v.keep_bonds && after != v.bonds_made - *v.bonds_broken)
    throw std::logic_error("internal error: a bond was lost in a neighbour-list rebuild");
  if (profile_) profile_->neighbour += omp_get_wtime() - t0;
}

PackedParticle* Stepper::lines(int cur) { return buf_.lines[team_ > 1 ? cur : 0].data(); }

void Stepper::sync() const {
  if (team_ > 1) {
#pragma omp barrier
  }
}

void Stepper::size_buffers() {
  StepBuffers& b = buf_;
  const std::size_t n = p_->size(), np = pl_->size();
  nblk_ = (np + kBlock - 1) / kBlock;
  b.lines[0].resize(n);
  if (team_ > 1) b.lines[1].resize(n);
  b.xi_alt.resize(np), b.bond_alt.resize(np);
  if (law_ == TangentialLaw::Paper) b.ftl_alt.resize(2 * np);
  b.blk[0].resize(nblk_), b.blk[1].resize(nblk_);
  b.lanes.resize(nblk_);
  b.thread.resize(std::max<std::size_t>(b.thread.size(), team_));
  // so that a halo is built inside the region without allocating (an exception could not leave it)
  const std::size_t halo_max = team_ > 1 ? halo_bound(*pl_, n) : 0;
  for (int t = 0; t < team_; ++t) {
    ThreadScratch& ts = b.thread[t];
    ts.sum.resize(n);  // (zero: every gather leaves its particles' sums so)
    ts.head.resize(halo_max);
    ts.halo.pair.reserve(halo_max), ts.halo.first.reserve(halo_max), ts.halo.second.reserve(halo_max);
  }
}

void Stepper::resplit() {
  StepBuffers& b = buf_;
  const std::size_t n = p_->size(), np = pl_->size();
  const int32_t* first = pl_->first().data();
  b.split_q.assign(team_ + 1, nblk_);
  b.split_k.assign(team_ + 1, static_cast<int32_t>(n));
  b.split_q[0] = 0, b.split_k[0] = 0;
  // The balance has one share per thread asked for; a smaller team (OMP_DYNAMIC) runs on one range, and
  // so does a list not in slot order, where a halo pair may come after a thread's own pairs (the particles'
  // sums go in pair order: halo first). Every list the stepper builds is in slot order.
  const bool shares = team_ == threads_ && pl_->reach() < static_cast<int32_t>(n);
  for (int t = 1; t < team_; ++t) {
    b.split_q[t] = shares ? balance_.begin(t, nblk_) : nblk_;
    const std::size_t q = b.split_q[t] * kBlock;
    b.split_k[t] = std::max(b.split_k[t - 1], q < np ? first[q] : static_cast<int32_t>(n));
  }
  if (shares)  // what each thread was given of the pairs (the last block may be short): its speed is read from it
    for (int t = 0; t < team_; ++t) {
      const std::size_t q0 = std::min(np, b.split_q[t] * kBlock), q1 = std::min(np, b.split_q[t + 1] * kBlock);
      balance_.worked(t, np > 0 ? double(q1 - q0) / double(np) : 0.0);
    }
}

// Its halo and the end of its interior pairs for its range (engine/halo.hpp).
void Stepper::build_halo(int t) {
  ThreadScratch& ts = buf_.thread[t];
  const StepBuffers& b = buf_;
  const std::size_t np = pl_->size();
  const std::size_t q0 = std::min(np, b.split_q[t] * kBlock);
  ts.head_slot = b.split_k[t], ts.head_end = q0;
  if (team_ == 1) {
    ts.halo.pair.clear(), ts.halo.first.clear(), ts.halo.second.clear();
    ts.interior_end = np;
    return;
  }
  const PairRange r{q0, std::min(np, b.split_q[t + 1] * kBlock), b.split_k[t], b.split_k[t + 1]};
  ts.interior_end = find_halo(*pl_, p_->size(), r, ts.halo);
  // The halo's pairs come before its own in pair order (they are earlier threads'), so the particles they
  // reach add its own pairs only after them: those pairs are the head, the pairs whose `first` is below
  // head_slot (in slot order, all of them lie before head_end).
  auto own = [&](int32_t k) { return k >= r.klo && k < r.khi; };
  for (std::size_t h = 0; h < ts.halo.pair.size(); ++h) {
    if (own(ts.halo.first[h])) ts.head_slot = std::max(ts.head_slot, ts.halo.first[h] + 1);
    if (own(ts.halo.second[h])) ts.head_slot = std::max(ts.head_slot, ts.halo.second[h] + 1);
  }
  const int32_t* first = pl_->first().data();
  ts.head_end = static_cast<std::size_t>(std::lower_bound(first + q0, first + ts.interior_end, ts.head_slot) - first);
  if (ts.head_end - q0 > ts.head.size())  // (a range that starts before its first particle's pairs): none before the wait
    ts.interior_end = ts.head_end = q0;
}

uint64_t Stepper::kick_range(int t, int cur) {
  Particles& p = *p_;
  PackedParticle* pk = lines(cur);
  const double* xr = pl_->x_ref().data();
  const double* zr = pl_->z_ref().data();
  uint64_t m = 0;
  for (int32_t k = buf_.split_k[t]; k < buf_.split_k[t + 1]; ++k)
    m = std::max(m, kick_and_pack(dt_, h_, p.x[k], p.z[k], p.vx[k], p.vz[k], p.omega[k], p.fx[k], p.fz[k],
                                  p.torque[k], p.inv_mass[k], p.inv_inertia[k], p.radius[k], xr[k], zr[k], pk[k]));
  return m;
}

void Stepper::pack_range(int t, int cur) {
  const Particles& p = *p_;
  PackedParticle* pk = lines(cur);
  for (int32_t k = buf_.split_k[t]; k < buf_.split_k[t + 1]; ++k)
    pk[k] = {p.x[k], p.z[k], p.vx[k], p.vz[k], p.vx_pred[k], p.vz_pred[k], p.omega[k], p.radius[k]};
}

// The staged law on stage [s0, s1) of the list, from the springs and bonds of copy `cur` into the other copy.
void Stepper::stage_law(std::size_t s0, std::size_t s1, int cur, PairStage& st, StageOut& out) {
  StepBuffers& sb = buf_;
  PairList& pl = *pl_;
  double* xi[2] = {pl.spring_mut().data(), sb.xi_alt.data()};
  uint8_t* bond[2] = {pl.bonded_mut().data(), sb.bond_alt.data()};
  const bool paper = law_ == TangentialLaw::Paper;
  double* ftl[2] = {paper ? pl.last_force_mut().data() + 2 * s0 : nullptr, paper ? sb.ftl_alt.data() + 2 * s0 : nullptr};
  stage_pairs(buf_.lines[team_ > 1 ? cur : 0].data(), pl.first().data(), pl.second().data(), s0, s1, st);
  law_stage(st, s1 - s0, xi[cur] + s0, xi[cur ^ 1] + s0, bond[cur] + s0, bond[cur ^ 1] + s0, out, ftl[cur],
            ftl[cur ^ 1]);
}

namespace {
// Each pair's force to its two particles, in pair order: every particle's sum then adds its pairs in the
// order the list gives them, from zero, whatever the stages and threads (k is `first`: +f; `second`: -f,
// which adds exactly what subtracting f would). With Checked, only to the particles [lo, hi).
template <bool Checked>
inline void add_forces(const StageOut& o, const int32_t* __restrict first, const int32_t* __restrict second,
                       std::size_t m, ForceSum* __restrict sum, int32_t lo, int32_t hi) {
  for (std::size_t p = 0; p < m; ++p) {
    const int32_t i = first[p], j = second[p];
    const Force4 f = {o.fx[p], o.fz[p], o.ft[p], 0.0}, g = {-o.fx[p], -o.fz[p], o.ft[p], 0.0};
    if (!Checked || (i >= lo && i < hi)) add_force(sum[i], f);
    if (!Checked || (j >= lo && j < hi)) add_force(sum[j], g);
  }
}
}  // namespace

// Pairs lo..end of thread t's blocks: the law stage by stage, each stage's sums into its blocks' lanes and
// its forces into the thread's particle sums, to all of them or to its own particles from head_slot (the
// head, before the halo is added: `head` keeps the forces for the rest), or to its own (after the wait).
void Stepper::pairs(std::size_t lo, std::size_t end, int cur, int t, Adds adds) {
  ThreadScratch& ts = buf_.thread[t];
  const int32_t *first = pl_->first().data(), *second = pl_->second().data();
  const int32_t klo = buf_.split_k[t], khi = buf_.split_k[t + 1];
  const std::size_t q0 = std::min(pl_->size(), buf_.split_q[t] * kBlock);
  PairStage st;
  StageOut out;
  for (std::size_t s0 = lo; s0 < end; s0 += kStagePairs) {
    const std::size_t s1 = std::min(end, s0 + kStagePairs), m = s1 - s0;
    stage_law(s0, s1, cur, st, out);
    add_to_lanes(s0, s1, out);
    if (adds == Adds::All) {
      add_forces<false>(out, first + s0, second + s0, m, ts.sum.data(), 0, 0);
    } else if (adds == Adds::AfterHead) {
      add_forces<true>(out, first + s0, second + s0, m, ts.sum.data(), ts.head_slot, khi);
      for (std::size_t p = 0; p < m; ++p) ts.head[s0 - q0 + p] = ForceSum{out.fx[p], out.fz[p], out.ft[p], 0.0};
    } else {
      add_forces<true>(out, first + s0, second + s0, m, ts.sum.data(), klo, khi);
    }
  }
}

// The head's forces to the particles below head_slot, in pair order, after the halo's.
void Stepper::head_pairs_after_halo(int t) {
  ThreadScratch& ts = buf_.thread[t];
  const int32_t *first = pl_->first().data(), *second = pl_->second().data();
  const int32_t klo = buf_.split_k[t], hs = ts.head_slot;
  const std::size_t q0 = std::min(pl_->size(), buf_.split_q[t] * kBlock);
  ForceSum* sum = ts.sum.data();
  for (std::size_t q = q0; q < ts.head_end; ++q) {
    const ForceSum& h = ts.head[q - q0];
    const Force4 f = {h.fx, h.fz, h.ft, 0.0}, g = {-h.fx, -h.fz, h.ft, 0.0};
    if (first[q] >= klo && first[q] < hs) add_force(sum[first[q]], f);
    if (second[q] >= klo && second[q] < hs) add_force(sum[second[q]], g);
  }
}

void Stepper::clear_sums(int t) {
  ForceSum* sum = buf_.thread[t].sum.data();
  for (int32_t k = buf_.split_k[t]; k < buf_.split_k[t + 1]; ++k) sum[k] = ForceSum{};
}

void Stepper::law_stage(const PairStage& st, std::size_t m, const double* xi_in, double* xi_out, const uint8_t* b_in,
                        uint8_t* b_out, StageOut& o, const double* ftl_in, double* ftl_out) const {
  using L = TangentialLaw;
  using C = FrictionCap;
  if (law_ == L::Spring && cap_ == C::Contact)
    staged_law<L::Spring, C::Contact>(c_, st, 0, m, xi_in, xi_out, b_in, b_out, o.fx, o.fz, o.ft, o.diss, o.broken,
                                      o.ov);
  else if (law_ == L::Spring)
    staged_law<L::Spring, C::Net>(c_, st, 0, m, xi_in, xi_out, b_in, b_out, o.fx, o.fz, o.ft, o.diss, o.broken, o.ov);
  else if (cap_ == C::Contact)
    staged_law<L::Paper, C::Contact>(c_, st, 0, m, xi_in, xi_out, b_in, b_out, o.fx, o.fz, o.ft, o.diss, o.broken,
                                     o.ov, ftl_in, ftl_out);
  else
    staged_law<L::Paper, C::Net>(c_, st, 0, m, xi_in, xi_out, b_in, b_out, o.fx, o.fz, o.ft, o.diss, o.broken, o.ov,
                                 ftl_in, ftl_out);
}

void Stepper::swap_state() {
  pl_->spring_mut().swap(buf_.xi_alt), pl_->bonded_mut().swap(buf_.bond_alt);
  if (law_ == TangentialLaw::Paper) pl_->last_force_mut().swap(buf_.ftl_alt);
}

// The block sums, added as the pairs are computed. The energies go in kLanes lanes, lane l of a block
// summing its pairs l, l + kLanes, ... in pair order (a block starts at a multiple of kLanes, so pair q's lane
// is q % kLanes, whatever the stages), and the lanes are then added in lane order: a fixed order set by the
// block alone (the same bits for any thread count), and kLanes independent chains of additions, which the
// compiler keeps in one vector register, instead of one chain that waits 4 cycles an addition
// (docs/performance.md, "Block sums").
void Stepper::add_to_lanes(std::size_t s0, std::size_t s1, const StageOut& out) {
  const Lanes zero = {}, one = zero + 1.0;
  for (std::size_t q = s0; q < s1;) {
    BlockLanes& bl = buf_.lanes[q / kBlock];
    const std::size_t bend = std::min(s1, (q / kBlock + 1) * kBlock);
    Lanes diss = load_lanes(bl.diss), broken = load_lanes(bl.broken), maxov = load_lanes(bl.maxov),
          nbroke = load_lanes(bl.nbroke);
    auto one_pair = [&](std::size_t q) {  // (a stage's or a block's ends, off the lanes' alignment)
      const std::size_t o = q - s0, l = q % kLanes;
      diss[l] += out.diss[o], broken[l] += out.broken[o];
      maxov[l] = out.ov[o] > maxov[l] ? out.ov[o] : maxov[l];
      nbroke[l] += out.broken[o] > 0.0 ? 1.0 : 0.0;  // C * gap > 0 for a bond that broke (gap > R_c >= 0)
    };
    for (; q < bend && q % kLanes != 0; ++q) one_pair(q);
    for (; q + kLanes <= bend; q += kLanes) {
      const std::size_t at = q - s0;
      const Lanes d = load_lanes(out.diss + at), e = load_lanes(out.broken + at), o = load_lanes(out.ov + at);
      diss += d, broken += e;
      maxov = o > maxov ? o : maxov;
      nbroke += e > zero ? one : zero;
    }
    for (; q < bend; ++q) one_pair(q);
    store_lanes(bl.diss, diss), store_lanes(bl.broken, broken), store_lanes(bl.maxov, maxov);
    store_lanes(bl.nbroke, nbroke);
  }
}

void Stepper::clear_lanes(int t) {
  for (std::size_t b = buf_.split_q[t]; b < buf_.split_q[t + 1]; ++b) buf_.lanes[b] = BlockLanes{};
}

void Stepper::block_sums(std::size_t b, int cur) {
  const BlockLanes& bl = buf_.lanes[b];
  double sd = bl.diss[0], se = bl.broken[0], so = bl.maxov[0], sn = bl.nbroke[0];
  for (std::size_t l = 1; l < kLanes; ++l) {
    sd += bl.diss[l], se += bl.broken[l], sn += bl.nbroke[l];
    so = bl.maxov[l] > so ? bl.maxov[l] : so;
  }
  BlockSums& bs = buf_.blk[cur];
  bs.diss[b] = sd, bs.broken[b] = se, bs.overlap[b] = so, bs.nbroke[b] = static_cast<int64_t>(sn);
}

// The halo's pairs, staged and computed as their owner computes them, from the springs and bonds of
// the step's start (the owner writes the other copy); only their forces to its own particles are kept.
void Stepper::halo_pairs(int t, int cur) {
  ThreadScratch& ts = buf_.thread[t];
  const std::size_t nh = ts.halo.pair.size();
  if (nh == 0) return;
  const double* xi = cur == 0 ? pl_->spring().data() : buf_.xi_alt.data();
  const uint8_t* bond = cur == 0 ? pl_->bonded().data() : buf_.bond_alt.data();
  const double* ftl = cur == 0 ? pl_->last_force().data() : buf_.ftl_alt.data();
  const bool paper = law_ == TangentialLaw::Paper;
  const PackedParticle* pk = lines(cur);
  PairStage st;
  StageOut out;
  alignas(64) double xi_in[kStagePairs], xi_out[kStagePairs];
  alignas(64) double ftl_in[2 * kStagePairs], ftl_out[2 * kStagePairs];
  alignas(64) uint8_t b_in[kStagePairs], b_out[kStagePairs];
  for (std::size_t s0 = 0; s0 < nh; s0 += kStagePairs) {
    const std::size_t m = std::min(nh - s0, kStagePairs);
    stage_pairs(pk, ts.halo.first.data() + s0, ts.halo.second.data() + s0, 0, m, st);
    for (std::size_t o = 0; o < m; ++o) xi_in[o] = xi[ts.halo.pair[s0 + o]], b_in[o] = bond[ts.halo.pair[s0 + o]];
    if (paper)
      for (std::size_t o = 0; o < m; ++o) {
        const std::size_t q = static_cast<std::size_t>(ts.halo.pair[s0 + o]);
        ftl_in[2 * o] = ftl[2 * q], ftl_in[2 * o + 1] = ftl[2 * q + 1];
      }
    law_stage(st, m, xi_in, xi_out, b_in, b_out, out, ftl_in, ftl_out);
    add_forces<true>(out, ts.halo.first.data() + s0, ts.halo.second.data() + s0, m, ts.sum.data(), buf_.split_k[t],
                     buf_.split_k[t + 1]);
  }
}

uint64_t Stepper::gather(int t, int cur, bool kick, bool commit) {
  Particles& p = *p_;
  const StepBuffers& sb = buf_;
  ForceSum* __restrict sum = buf_.thread[t].sum.data();
  const PackedParticle* now = lines(cur);
  PackedParticle* next = lines(cur ^ 1);  // one thread: the same lines, in place
  const double *__restrict xr = pl_->x_ref().data(), *__restrict zr = pl_->z_ref().data();
  double *__restrict x = p.x.data(), *__restrict z = p.z.data(), *__restrict theta = p.theta.data();
  double *__restrict vx_out = p.vx.data(), *__restrict vz_out = p.vz.data(), *__restrict w_out = p.omega.data();
  double *__restrict fx_out = p.fx.data(), *__restrict fz_out = p.fz.data(), *__restrict tq_out = p.torque.data();
  const double *__restrict mass = p.mass.data(), *__restrict r = p.radius.data();
  const double *__restrict inv_m = p.inv_mass.data(), *__restrict inv_i = p.inv_inertia.data();
  const double g = v_.params->gravity, dt = dt_, h = h_;
  uint64_t m = 0;
  for (int32_t k = sb.split_k[t]; k < sb.split_k[t + 1]; ++k) {
    const ForceSum f = sum[k];
    sum[k] = ForceSum{};
    const double fx = f.fx, fz = f.fz - mass[k] * g, tq = -r[k] * f.ft;
    // the step's end: its angle, and the second half kick on its half-step velocities
    const PackedParticle c = now[k];
    theta[k] = drifted_angle(dt, theta[k], c);
    const Velocities v = second_half_kick(h, c, fx, fz, tq, inv_m[k], inv_i[k]);
    if (commit) {  // the step's end into the state arrays (the run's last step, or its overlap stop)
      x[k] = c.x, z[k] = c.z;
      vx_out[k] = v.vx, vz_out[k] = v.vz, w_out[k] = v.w;
      fx_out[k] = fx, fz_out[k] = fz, tq_out[k] = tq;
    }
    if (kick)  // the next step's first half kick and drift, into its packed line only
      m = std::max(m, kick_and_pack(dt, h, c.x, c.z, v.vx, v.vz, v.w, fx, fz, tq, inv_m[k], inv_i[k], c.r, xr[k],
                                    zr[k], next[k]));
  }
  return m;
}

void Stepper::account(int par) {
  const BlockSums& bs = buf_.blk[par];
  for (std::size_t b = 0; b < nblk_; ++b) {
    *v_.dissipated += bs.diss[b];
    *v_.broken += bs.broken[b];
    *v_.bonds_broken += bs.nbroke[b];
  }
  *v_.max_overlap = overlap_of(par);
}

double Stepper::overlap_of(int par) const {
  const BlockSums& bs = buf_.blk[par];
  double maxov = 0;
  for (std::size_t b = 0; b < nblk_; ++b) maxov = std::max(maxov, bs.overlap[b]);
  return maxov;
}

void Stepper::rebuild(int cur) {
  Particles& p = *p_;
  if (cur == 1) swap_state();  // the list carries these
  // the kicked state into the arrays (positions binned, lines packed from them); the angle stays a step
  // behind, as everywhere: the next gather adds its drift
  const PackedParticle* pk = lines(cur);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const PackedParticle& c = pk[k];
    p.x[k] = c.x, p.z[k] = c.z, p.vx[k] = c.vx, p.vz[k] = c.vz;
    p.vx_pred[k] = c.ux, p.vz_pred[k] = c.uz, p.omega[k] = c.w;
  }
  rebuild_pairs(v_);
  size_buffers();
  resplit();
}

void Stepper::arrive(int t, uint64_t v) {
  if (team_ == 1) return;
  arrived_[t].v.store(v, std::memory_order_release);
  arrived_[t].v.notify_all();  // a waiter that stopped spinning sleeps on it (cheap when none does)
}

// How long a thread spins at the split barrier before it sleeps, read as libgomp reads it for its own
// barriers: none with OMP_WAIT_POLICY=passive, GOMP_SPINCOUNT rounds when set (README "Threads"), else
// 20 000; short when the threads outnumber the cores (the thread waited for may not be running).
int Stepper::spin_limit(int team) {
  static const int limit = [] {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    if (policy && strcasecmp(policy, "passive") == 0) return 0;
    const char* count = std::getenv("GOMP_SPINCOUNT");
    if (count && *count) {
      char* end = nullptr;
      const long long v = std::strtoll(count, &end, 10);
      if (*end == '\0' && v >= 0) return static_cast<int>(std::min<long long>(v, 1 << 30));
    }
    return 20000;
  }();
  const auto cores = static_cast<int>(std::thread::hardware_concurrency());
  return cores > 0 && team > cores ? std::min(limit, 100) : limit;
}

// Until every thread has arrived at v (its writes before arriving are then visible here): spins up to
// spin_limit_ rounds, then sleeps until the counter changes (C++20 atomic wait, a futex on Linux).
void Stepper::wait_all(uint64_t v) const {
  if (team_ == 1) return;
  for (int u = 0; u < team_; ++u) {
    int spins = 0;
    for (uint64_t seen = arrived_[u].v.load(std::memory_order_acquire); seen < v;
         seen = arrived_[u].v.load(std::memory_order_acquire)) {
      if (spins++ < spin_limit_)
        TALUS_PAUSE();
      else
        arrived_[u].v.wait(seen, std::memory_order_acquire);
    }
  }
}

// The thread's pair work of a step after the wait, in the pair order of its particles' sums: its halo,
// its head's forces to the particles the halo reaches, the pairs that reach later threads' particles; then
// its blocks' sums.
void Stepper::boundary_pairs(int t, int cur) {
  const StepBuffers& sb = buf_;
  const ThreadScratch& mine = buf_.thread[t];
  halo_pairs(t, cur);
  head_pairs_after_halo(t);
  pairs(mine.interior_end, std::min(pl_->size(), sb.split_q[t + 1] * kBlock), cur, t, Adds::Own);
  for (std::size_t b = sb.split_q[t]; b < sb.split_q[t + 1]; ++b) block_sums(b, cur);
}

void Stepper::interior_pairs(int t, int cur) {
  const ThreadScratch& mine = buf_.thread[t];
  clear_lanes(t);
  pairs(std::min(pl_->size(), buf_.split_q[t] * kBlock), mine.head_end, cur, t, Adds::AfterHead);
  pairs(mine.head_end, mine.interior_end, cur, t, Adds::All);
}

// One thread's part of advance(): its steps, each in the phases of stepper.hpp. A rebuild found at the
// wait drops the interior pairs just computed (they wrote only next-step copies) and computes them again
// after it; a new split of the work goes through full barriers, after a gather.
void Stepper::run(int t, int team) {
  if (t == 0 && team != team_) team_ = team, resplit();  // a smaller team than asked: this thread alone
  sync();
  const bool balanced = team > 1 && team == threads_;
  PhaseClock clock(balanced || profile_);
  build_halo(t);
  int cur = 0;
  disp_[cur][t].bits = kick_range(t, cur);  // the run's first half kick and drift, from the arrays
  clock.work(&PhaseTimes::kick);
  double kick = clock.take_work();          // noted with the first step: the balance counts one note a step
  arrive(t, 1);
  uint64_t j = 0;
  for (;; ++j) {
    clock.skip();
    if (j < done_limit_) interior_pairs(t, cur);
    clock.work(&PhaseTimes::pairs);
    wait_all(j + 1);
    clock.wait();
    // Every thread takes the same decisions from the same data; only thread 0 writes what they share.
    if (t == 0 && j > 0) account(cur ^ 1);
    if (run_ends(j, cur)) {
      if (j < done_limit_) clear_sums(t);  // the interior pairs of the step not taken
      break;
    }
    clock.skip();
    if (moved_half_skin(cur, team) && !rebuild_together(t, cur, clock)) break;
    boundary_pairs(t, cur);
    clock.work(&PhaseTimes::pairs);
    // The state arrays take the step's end only where a run of steps can end: its last step, or (one
    // thread, which has every block's sums here) a step past the overlap limit. Several threads do not
    // know the others' sums yet, and commit every step.
    const bool more = j + 1 < done_limit_;
    const bool commit = !more || team > 1 || overlap_of(cur) > overlap_limit_;
    disp_[cur ^ 1][t].bits = gather(t, cur, more, commit);
    clock.work(&PhaseTimes::gather);
    note_step(t, balanced, clock, kick);
    kick = 0;
    arrive(t, j + 2);
    cur ^= 1;
    if (balanced && j + 1 < done_limit_ && (step0_ + j + 1) % LoadBalance::kWindow == 0) split_anew(t, clock);
  }
  if (t == 0) done_ = j, final_cur_ = cur, kick0_ = clock.times().kick;
  if (profile_) profile_->thread[t] += clock.times();
}

// After the wait of step j: whether the run ends here (its n steps done, or the last step past the
// overlap limit).
bool Stepper::run_ends(uint64_t j, int cur) const {
  return j == done_limit_ || (j > 0 && overlap_of(cur ^ 1) > overlap_limit_);
}

// Whether some particle moved more than half the skin since the list was built (the last step's
// displacements, which every thread has written by the wait).
bool Stepper::moved_half_skin(int cur, int team) const {
  uint64_t m = 0;
  for (int u = 0; u < team; ++u) m = std::max(m, disp_[cur][u].bits);
  return bits_to_double(m) > half_skin2_;
}

// Thread 0 rebuilds the list while the others wait; then every thread packs its lines from the arrays,
// finds its halo and computes its interior pairs again, on the new list. False when the rebuild threw
// (the state is then in the list's copy, as after a rebuild: cur is 0 either way).
bool Stepper::rebuild_together(int t, int& cur, PhaseClock& clock) {
  clear_sums(t);  // the interior pairs just computed are dropped
  sync();  // every thread has read the last step's sums and displacements
  if (t == 0) {
    try {
      rebuild(cur);
    } catch (...) {
      error_ = std::current_exception();
      aborted_ = true;
    }
  }
  sync();
  clock.spent(&PhaseTimes::rebuild);
  cur = 0;
  if (aborted_) return false;
  pack_range(t, cur);
  build_halo(t);
  clock.spent(&PhaseTimes::pack);
  sync();  // the lines are packed
  clock.skip();
  interior_pairs(t, cur);
  clock.work(&PhaseTimes::pairs);
  return true;
}

// The step's work (its pairs and gather, not its wait; with the run's first kick for its first step) to
// the balance, before arriving (thread 0 reads the notes after a full barrier), and to the profile's log.
void Stepper::note_step(int t, bool balanced, PhaseClock& clock, double kick) {
  const double work = clock.take_work(), waited = clock.take_wait();
  if (balanced) balance_.note(t, work + kick);
  if (profile_ && profile_->keep_log) {  // (room reserved by advance)
    profile_->step_work[t].push_back(static_cast<float>(work * 1e6));
    profile_->step_wait[t].push_back(static_cast<float>(waited * 1e6));
  }
}

// A new split of the work at a window's end, between two full barriers after a gather: every line is
// written, whoever owns it next.
void Stepper::split_anew(int t, PhaseClock& clock) {
  clock.skip();
  sync();
  if (t == 0) balance_.update(), resplit();
  sync();
  build_halo(t);
  clock.spent(&PhaseTimes::split);
}

uint64_t Stepper::advance(const StepView& v, uint64_t n, double overlap_limit) {
  if (n == 0) return 0;
  begin(v);
  done_limit_ = n, overlap_limit_ = overlap_limit;
  step0_ = *v.steps;
  half_skin2_ = 0.25 * pl_->skin() * pl_->skin();
  disp_[0].assign(threads_, Slot{}), disp_[1].assign(threads_, Slot{});
  arrived_ = std::vector<Arrival>(threads_);
  const int threads = threads_;
  team_ = threads;  // before the region: every thread reads it
  spin_limit_ = spin_limit(threads);
  size_buffers();   // allocations out of the region, where an exception could not be passed on: inside
                    // it only a rebuild allocates, and its exception is caught and passed on below
  const double t0 = profile_ ? omp_get_wtime() : 0.0, neighbour0 = profile_ ? profile_->neighbour : 0.0;
  if (profile_) profile_->reserve(threads, n);
  // A window that ended with the last run of steps: the loop updates only between two of its own steps (a
  // new split needs the next step's lines), so a run that ends on a window's end leaves it to this one.
  // Without it, runs of steps in multiples of the window (`talus run` steps 10^6 / N at a time: 100 at
  // N = 10 000) would never move the shares. (An empty window leaves them as they are.)
  if (threads > 1 && step0_ % LoadBalance::kWindow == 0) balance_.update();
  resplit();
  if (threads > 1) {
#pragma omp parallel num_threads(threads)
    {
      if (omp_get_num_threads() == threads)
        run(omp_get_thread_num(), threads);
      else if (omp_get_thread_num() == 0)  // a smaller team than asked (OMP_DYNAMIC, OMP_THREAD_LIMIT)
        run(0, 1);
    }
  } else {
    run(0, 1);
  }
  if (final_cur_ == 1) swap_state();
  if (team_ != threads) balance_.drop_window();  // a smaller team noted nothing and closed no window
  *v_.steps += done_;
  *v_.time = double(*v_.steps) * dt_;  // a product, not a running sum: exact on resume
  if (profile_) {
    const double wall = omp_get_wtime() - t0, neighbour = profile_->neighbour - neighbour0;
    profile_->integrate += kick0_;  // the run's first half kick; the later ones are in the gather
    profile_->force += wall - neighbour - kick0_;
  }
  if (error_) std::rethrow_exception(error_);
  return done_;
}

void Stepper::evaluate(const StepView& v) {
  begin(v);
  team_ = 1;
  size_buffers();
  resplit();
  const double t0 = profile_ ? omp_get_wtime() : 0.0;
  pack_range(0, 0);
  build_halo(0);
  interior_pairs(0, 0);
  for (std::size_t b = 0; b < nblk_; ++b) block_sums(b, 0);
  swap_state();
  account(0);
  // forces only: nothing moves (the next run of steps starts from them with its first half kick)
  Particles& p = *p_;
  ForceSum* sum = buf_.thread[0].sum.data();
  const double g = v_.params->gravity;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const ForceSum f = sum[k];
    sum[k] = ForceSum{};
    p.fx[k] = f.fx, p.fz[k] = f.fz - p.mass[k] * g, p.torque[k] = -p.radius[k] * f.ft;
  }
  if (profile_) profile_->force += omp_get_wtime() - t0;
}

}  // namespace talus
