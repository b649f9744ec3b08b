#include "pair_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace talus {

namespace {
inline bool interacts(Kind a, Kind b) {
  if (a == Kind::Lost || b == Kind::Lost) return false;
  return a == Kind::Mobile || b == Kind::Mobile;
}
}  // namespace

void PairList::rebuild(Particles& p, double range, double skin, bool reorder) {
  check_names(p);
  const Bins bins = bin(p, range + skin, reorder);
  set_old_aside(skin);
  list_pairs(p, bins);
  carry_state(reorder);
  x_ref_ = p.x;
  z_ref_ = p.z;
  ids_ = p.id;
  build_incidence(p.size());
}

// The slots the list names must still hold the particles it was built for (particles may have been
// appended since, not removed or moved): else the carry-over would give pairs other pairs' state.
void PairList::check_names(const Particles& p) const {
  if (!first_.empty() && (ids_.size() > p.size() || !std::equal(ids_.begin(), ids_.end(), p.id.begin())))
    throw std::logic_error("internal error: the pair list names particles that have moved or gone (the particles "
                           "were compacted or reordered without PairList::compact)");
}

// Square bins no smaller than the largest interaction distance (2 max R + cutoff, listed when gap <
// cutoff), and the particles sorted by bin, stable in slot order (a counting sort: deterministic); when
// `reorder`, the particles are permuted into that order (slot k then holds what was scratch_.order[k]).
PairList::Bins PairList::bin(Particles& p, double cutoff, bool reorder) {
  const std::size_t n = p.size();
  double r_max = 0, xmin = std::numeric_limits<double>::max(), zmin = xmin;
  double xmax = std::numeric_limits<double>::lowest(), zmax = xmax;
  for (std::size_t k = 0; k < n; ++k) {
    r_max = std::max(r_max, p.radius[k]);
    xmin = std::min(xmin, p.x[k]), xmax = std::max(xmax, p.x[k]);
    zmin = std::min(zmin, p.z[k]), zmax = std::max(zmax, p.z[k]);
  }
  Bins g;
  g.cutoff = cutoff;
  const double cell = 2.0 * r_max + cutoff;
  g.ncx = static_cast<int64_t>(std::floor((xmax - xmin) / cell)) + 1;
  g.ncz = static_cast<int64_t>(std::floor((zmax - zmin) / cell)) + 1;
  std::vector<int64_t>& cell_of = scratch_.cell_of;
  cell_of.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto cx = std::min<int64_t>(g.ncx - 1, static_cast<int64_t>((p.x[k] - xmin) / cell));
    const auto cz = std::min<int64_t>(g.ncz - 1, static_cast<int64_t>((p.z[k] - zmin) / cell));
    cell_of[k] = cz * g.ncx + cx;
  }
  std::vector<int32_t>& cell_start = scratch_.cell_start;
  cell_start.assign(static_cast<std::size_t>(g.ncx * g.ncz) + 1, 0);
  for (std::size_t k = 0; k < n; ++k) ++cell_start[cell_of[k] + 1];
  for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
  std::vector<int32_t>& order = scratch_.order;
  order.resize(n);
  std::vector<int32_t>& fill = scratch_.fill;
  fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t k = 0; k < n; ++k) order[fill[cell_of[k]]++] = static_cast<int32_t>(k);
  std::vector<int32_t>& slot_in_cell_order = scratch_.slot_in_cell_order;  // cell-sorted position -> slot
  slot_in_cell_order.resize(n);
  if (reorder) {
    p.permute(order);  // slot k now holds what was order[k]: slots are in bin order
    for (std::size_t k = 0; k < n; ++k) slot_in_cell_order[k] = static_cast<int32_t>(k);
  } else {
    slot_in_cell_order = order;
  }
  return g;
}

// The old list, set aside to carry its state over: its pairs, their springs and bonds, and its incidence
// (the pairs of each old slot), which finds a new pair's old self among one particle's few pairs. Set
// aside only after the allocations of bin(): a rebuild that throws there leaves the list as it was (the
// stepper relies on it, engine/stepper.cpp).
void PairList::set_old_aside(double skin) {
  Scratch& old = scratch_;
  skin_ = skin;
  ++rebuilds_;
  old.first.swap(first_), old.second.swap(second_), old.xi.swap(xi_), old.bonded.swap(bonded_);
  old.ftl.swap(ftl_);
  old.inc_start.swap(inc_start_), old.inc_pair.swap(inc_pair_);
}

// The pairs: for each particle (in bin order), its own bin after it and four neighbour bins.
void PairList::list_pairs(const Particles& p, const Bins& g) {
  const std::vector<int32_t>& cell_start = scratch_.cell_start;
  const std::vector<int32_t>& slot_in_cell_order = scratch_.slot_in_cell_order;
  first_.clear(), second_.clear(), xi_.clear(), bonded_.clear();
  const int64_t stencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  auto consider = [&](int32_t i, int32_t j) {
    if (!interacts(p.kind[i], p.kind[j])) return;
    const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
    const double reach = p.radius[i] + p.radius[j] + g.cutoff;
    if (dx * dx + dz * dz < reach * reach) {
      first_.push_back(i), second_.push_back(j);
    }
  };
  for (int64_t cz = 0; cz < g.ncz; ++cz)
    for (int64_t cx = 0; cx < g.ncx; ++cx) {
      const int64_t c = cz * g.ncx + cx;
      for (int32_t a = cell_start[c]; a < cell_start[c + 1]; ++a) {
        const int32_t i = slot_in_cell_order[a];
        for (int32_t b = a + 1; b < cell_start[c + 1]; ++b) consider(i, slot_in_cell_order[b]);
        for (const auto& s : stencil) {
          const int64_t nxc = cx + s[0], nzc = cz + s[1];
          if (nxc < 0 || nxc >= g.ncx || nzc >= g.ncz) continue;
          const int64_t d = nzc * g.ncx + nxc;
          for (int32_t b = cell_start[d]; b < cell_start[d + 1]; ++b) consider(i, slot_in_cell_order[b]);
        }
      }
    }
}

// Springs and bonds carried over: the new pair (i, j) is the old pair of the old slots the two particles
// came from (the same two particles: the slots named the same ids, check_names), if there was one.
void PairList::carry_state(bool reorder) {
  const Scratch& old = scratch_;
  const std::vector<int32_t>& order = scratch_.order;
  const bool carry_ftl = !old.ftl.empty();
  const std::size_t old_slots = old.first.empty() ? 0 : old.inc_start.size() - 1;
  xi_.assign(first_.size(), 0.0);
  bonded_.assign(first_.size(), 0);
  if (carry_ftl)
    ftl_.assign(2 * first_.size(), 0.0);
  else
    ftl_.clear();
  if (old_slots == 0) return;
  for (std::size_t q = 0; q < first_.size(); ++q) {
    const int32_t a = reorder ? order[first_[q]] : first_[q], b = reorder ? order[second_[q]] : second_[q];
    if (static_cast<std::size_t>(std::max(a, b)) >= old_slots) continue;  // appended since: no old pairs
    for (int32_t e = old.inc_start[a]; e < old.inc_start[a + 1]; ++e) {
      const int32_t oq = old.inc_pair[e] >> 1;
      if ((old.inc_pair[e] & 1 ? old.first[oq] : old.second[oq]) == b) {
        xi_[q] = old.xi[oq], bonded_[q] = old.bonded[oq];
        if (carry_ftl) ftl_[2 * q] = old.ftl[2 * oq], ftl_[2 * q + 1] = old.ftl[2 * oq + 1];
        break;
      }
    }
  }
}

void PairList::compact(const std::vector<uint8_t>& keep) {
  std::vector<int32_t> slot(keep.size(), -1);
  int32_t kept = 0;
  for (std::size_t k = 0; k < keep.size(); ++k)
    if (keep[k]) slot[k] = kept++;
  std::size_t w = 0;
  for (std::size_t q = 0; q < first_.size(); ++q) {
    const int32_t a = slot[first_[q]], b = slot[second_[q]];
    if (a < 0 || b < 0) continue;
    first_[w] = a, second_[w] = b, xi_[w] = xi_[q], bonded_[w] = bonded_[q];
    if (!ftl_.empty()) ftl_[2 * w] = ftl_[2 * q], ftl_[2 * w + 1] = ftl_[2 * q + 1];
    ++w;
  }
  first_.resize(w), second_.resize(w), xi_.resize(w), bonded_.resize(w);
  if (!ftl_.empty()) ftl_.resize(2 * w);
  // (each covers the slots of the last rebuild: those of particles appended since have none to keep)
  keep_slots(x_ref_, keep), keep_slots(z_ref_, keep), keep_slots(ids_, keep);
  build_incidence(static_cast<std::size_t>(kept));
}

std::size_t PairList::make_bonds(const Particles& p, double rc) {
  std::size_t made = 0;
  for (std::size_t q = 0; q < first_.size(); ++q) {
    const int32_t i = first_[q], j = second_[q];
    if (!p.mobile(i) || !p.mobile(j)) continue;
    const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
    const double gap = std::sqrt(dx * dx + dz * dz) - p.radius[i] - p.radius[j];
    if (gap < rc) bonded_[q] = 1, ++made;
  }
  return made;
}

void PairList::build_incidence(std::size_t n) {
  reach_ = 0;
  for (std::size_t q = 0; q < first_.size(); ++q) {
    if (second_[q] <= first_[q] || (q > 0 && first_[q] < first_[q - 1])) {
      reach_ = static_cast<int32_t>(n);
      break;
    }
    reach_ = std::max(reach_, second_[q] - first_[q]);
  }
  inc_start_.assign(n + 1, 0);
  for (std::size_t q = 0; q < first_.size(); ++q) ++inc_start_[first_[q] + 1], ++inc_start_[second_[q] + 1];
  for (std::size_t k = 1; k <= n; ++k) inc_start_[k] += inc_start_[k - 1];
  inc_pair_.assign(2 * first_.size(), 0);
  std::vector<int32_t>& fill = scratch_.fill;
  fill.assign(inc_start_.begin(), inc_start_.end() - 1);
  for (std::size_t q = 0; q < first_.size(); ++q) {
    const auto e = static_cast<int32_t>(q << 1);
    inc_pair_[fill[first_[q]]++] = e;
    inc_pair_[fill[second_[q]]++] = e | 1;
  }
}

PairList::Raw PairList::raw() const {
  return Raw{first_, second_, xi_, bonded_, ftl_, x_ref_, z_ref_, skin_, rebuilds_};
}

void PairList::restore(const Raw& r, const std::vector<int32_t>& ids) {
  const std::size_t n_particles = ids.size();
  ids_ = ids;
  first_ = r.first, second_ = r.second, xi_ = r.xi, bonded_ = r.bonded, ftl_ = r.ftl;
  x_ref_ = r.x_ref, z_ref_ = r.z_ref, skin_ = r.skin, rebuilds_ = r.rebuilds;
  build_incidence(n_particles);
}

}  // namespace talus
