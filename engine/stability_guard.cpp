// The stability guard and the lost-particle check: a run that blows up or loses grains is
// stopped with a message naming the cause and the parameter to change, never written as a result.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "simulation.hpp"

namespace talus {

bool Simulation::record_blow_up(double height) {
  char buf[512];
  const Energy e = energy();
  const double total = e.total();
  const double R0 = params_.radius;
  const bool big_dt = params_.dt_factor > 0.05;
  if (!std::isfinite(total)) {
    std::snprintf(buf, sizeof buf,
                  "numerical blow-up: the state holds NaN or infinity at t = %.4g s; dt_factor %g is too large "
                  "for this stiffness%s",
                  time_, params_.dt_factor, big_dt ? " (use dt_factor <= 0.05)" : "");
    failure_ = buf;
    return true;
  }
  if (max_overlap_step_ > params_.max_overlap_ratio * R0) {
    std::snprintf(buf, sizeof buf,
                  "runaway overlap: two particles overlap by %.3g R0 (limit max_overlap_ratio = %g) at t = %.4g s; "
                  "%s",
                  max_overlap_step_ / R0, params_.max_overlap_ratio, time_,
                  big_dt ? "the time step is too large: use dt_factor <= 0.05"
                         : "the contacts are too soft for this column: raise kn");
    failure_ = buf;
    return true;
  }
  const double n = double(params_.particles);
  const double scale = params_.m0() * params_.gravity * height * n;
  if (total - e_ref_ > params_.energy_growth_tol * scale) {
    std::snprintf(buf, sizeof buf,
                  "energy growth: the total energy rose by %.3g m0 g H N since the start of the phase (limit "
                  "energy_growth_tol = %g) at t = %.4g s; the integration is unstable: use a smaller dt_factor "
                  "(now %g)",
                  (total - e_ref_) / scale, params_.energy_growth_tol, time_, params_.dt_factor);
    failure_ = buf;
    return true;
  }
  return false;
}

// A grain past the floor's end is lost: frozen, left out of everything, counted (docs/physics.md,
// "Lost grains"). A lone grain thrown ahead of the deposit does not touch the measurements (the front is the main mass's), so
// the run goes on and reports the count. The run fails only when the deposit itself reaches the end —
// a lost grain still touching, or bonded to, a mobile grain that is not lost with it: the pile spilling
// over — or when more than 1 % of the grains, and more than 10, are gone: then the floor cuts the runout.
bool Simulation::freeze_lost_grains() {
  const double R0 = params_.radius;
  auto past = [&](std::size_t k) {
    return p_.x[k] > column_.floor_end + 2.0 * R0 || p_.z[k] < -4.0 * R0 || p_.x[k] < -6.0 * R0;
  };
  int64_t newly = 0, spilling = 0;
  double worst_x = 0, worst_z = 0;
  const auto& start = pairs_.inc_start();
  const auto& inc = pairs_.inc_pair();
  std::vector<uint8_t>& bonded = pairs_.bonded_mut();
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if (!p_.mobile(k) || !past(k)) continue;
    bool attached = false;
    for (int32_t e = start[k]; e < start[k + 1]; ++e) {
      const int32_t q = inc[e] >> 1;
      const int32_t other = pairs_.first()[q] == int32_t(k) ? pairs_.second()[q] : pairs_.first()[q];
      const bool touching = forces_valid_ && Stepper::pair_overlap(p_, pairs_, q) > 0.0;
      attached |= p_.mobile(other) && !past(other) && (touching || bonded[q]);
      // A lost grain takes its bonds with it: count them as broken now, so that the bond count stays
      // that of the pair list (the next rebuild drops pairs with a lost grain).
      if (bonded[q]) bonded[q] = 0, ++bonds_broken_;
    }
    spilling += attached;
    worst_x = p_.x[k], worst_z = p_.z[k];
    p_.kind[k] = Kind::Lost;
    p_.inv_mass[k] = p_.inv_inertia[k] = 0;
    p_.vx[k] = p_.vz[k] = p_.omega[k] = 0;
    ++newly;
  }
  if (!newly) return false;
  lost_ += newly;
  forces_valid_ = false;
  if (!spilling && lost_ <= std::max<int64_t>(10, params_.particles / 100)) return false;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%lld particle(s) lost off the floor (one at x = %.4g m, z = %.3g m; the floor ends at %.4g m), %s: "
                "the runout exceeds the floor: raise floor_margin (now %g)",
                static_cast<long long>(lost_), worst_x, worst_z, column_.floor_end,
                spilling ? "one still touching or bonded to the deposit" : "more than 1 % of the grains and more than 10",
                params_.floor_margin);
  failure_ = buf;
  return true;
}

}  // namespace talus
