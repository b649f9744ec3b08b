// The Verlet neighbour list over spatial bins, and the state that lives on pairs: the
// tangential spring xi of a contact and the intact/broken flag of a bond. Both survive
// rebuilds and particle reordering: a new pair takes the state of the old pair of the same two particles.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "particles.hpp"

namespace talus {

class PairList {
 public:
  // Pairs of slots whose gap is below `range + skin`, grouped by the bin of `first`; pairs of
  // two immobile particles and pairs with a lost particle are left out (they exert nothing).
  std::size_t size() const { return first_.size(); }
  const std::vector<int32_t>& first() const { return first_; }
  const std::vector<int32_t>& second() const { return second_; }
  const std::vector<double>& spring() const { return xi_; }      // tangential spring xi [m]
  const std::vector<uint8_t>& bonded() const { return bonded_; } // 1 while the bond holds
  // Under the paper's tangential law only (else empty): each pair's tangential and dashpot forces of the last
  // step [N], two values a pair (2q, 2q + 1), which the law's energy accounting needs
  // (engine/contact_law.hpp); carried like the springs.
  const std::vector<double>& last_force() const { return ftl_; }
  // Starts carrying last_force, set to ft (twice the list's size), or stops (empty ft).
  void set_last_force(std::vector<double> ft) { ftl_ = std::move(ft); }

  // Incidence (CSR): the pairs of slot k are inc_pair[inc_start[k] .. inc_start[k+1]), in
  // increasing pair order, each encoded as (pair << 1) | (k is `second` of the pair).
  const std::vector<int32_t>& inc_start() const { return inc_start_; }
  const std::vector<int32_t>& inc_pair() const { return inc_pair_; }
  // How far in slots a pair reaches: when the list is in slot order (`first` never decreasing and
  // `second > first`, as a reordering rebuild and compact leave it), max(second - first); else the
  // particle count, which bounds nothing. A pair touching slots >= k then has first >= k - reach.
  int32_t reach() const { return reach_; }

  // Bins the particles, reorders them along the bins (when `reorder`), and lists the
  // pairs within range + skin. Tangential springs and bonds are carried over to the same particles' pair.
  // The bin size is 2 max(R) + range + skin, over all particles present.
  void rebuild(Particles& p, double range, double skin, bool reorder);
  // Particles were removed (Particles::compact with the same `keep`): drops their pairs and renumbers
  // the others' slots, so that the list again names the particles it was built for and the next
  // rebuild carries springs and bonds to the right pairs.
  void compact(const std::vector<uint8_t>& keep);
  std::size_t rebuilds() const { return rebuilds_; }
  double skin() const { return skin_; }
  const std::vector<double>& x_ref() const { return x_ref_; }  // positions at the last rebuild
  const std::vector<double>& z_ref() const { return z_ref_; }

  // Bonds every pair of mobile particles with gap < rc (docs/physics.md, "Bonds"). Returns the count.
  std::size_t make_bonds(const Particles& p, double rc);

  // Mutable access for the force loop.
  std::vector<double>& spring_mut() { return xi_; }
  std::vector<uint8_t>& bonded_mut() { return bonded_; }
  std::vector<double>& last_force_mut() { return ftl_; }

  // Checkpoint support: the list is restored verbatim so that a restored run is bitwise equal.
  struct Raw {
    std::vector<int32_t> first, second;
    std::vector<double> xi;
    std::vector<uint8_t> bonded;
    std::vector<double> ftl;  // last_force(): empty unless the paper's law
    std::vector<double> x_ref, z_ref;
    double skin = 0;
    std::size_t rebuilds = 0;
  };
  Raw raw() const;
  void restore(const Raw& r, const std::vector<int32_t>& ids);  // ids: the particles' p.id

 private:
  // rebuild()'s steps, in their order (engine/pair_list.cpp).
  struct Bins {
    int64_t ncx = 0, ncz = 0;  // bins across and up
    double cutoff = 0;         // listed when the gap is below it: range + skin
  };
  void check_names(const Particles& p) const;
  Bins bin(Particles& p, double cutoff, bool reorder);
  void set_old_aside(double skin);
  void list_pairs(const Particles& p, const Bins& bins);
  void carry_state(bool reorder);
  void build_incidence(std::size_t n);
  // The rebuild's working arrays, kept from one rebuild to the next (fresh ones cost more in page faults
  // on this VM than the work that fills them: docs/performance.md, "The pair list"), and the old list's pairs,
  // state and incidence while the new list takes over.
  struct Scratch {
    std::vector<int32_t> fill, cell_start, order, slot_in_cell_order;
    std::vector<int64_t> cell_of;
    std::vector<int32_t> first, second, inc_start, inc_pair;
    std::vector<double> xi, ftl;
    std::vector<uint8_t> bonded;
  } scratch_;
  std::vector<int32_t> first_, second_;
  std::vector<double> xi_, ftl_;
  std::vector<uint8_t> bonded_;
  std::vector<int32_t> inc_start_, inc_pair_;
  int32_t reach_ = 0;
  std::vector<int32_t> ids_;  // p.id of the slots the list names (rebuild, compact, restore)
  std::vector<double> x_ref_, z_ref_;  // positions at the last rebuild
  double skin_ = 0;
  std::size_t rebuilds_ = 0;
};

}  // namespace talus
