// Everything measured on one collapse (docs/measurements.md): what the store writes and the plots read.
// Plain data, no behaviour: analysis fills it, study writes it to HDF5.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace talus {

struct TimeSeries {  // one entry per sample; t = 0 at release
  std::vector<double> t;              // [s]
  std::vector<double> front;          // x_f(t) [m] from the left wall's inner face
  std::vector<double> eps;            // volume fraction of fine fragments (s = 1)
  std::vector<double> kinetic;        // [J]
  std::vector<double> potential;      // [J]
  std::vector<double> elastic;        // [J]
  std::vector<double> bond;           // [J] potential of intact bonds
  std::vector<double> dissipated;     // [J] since release
  std::vector<double> broken;         // [J] released by broken bonds since release
  std::vector<int64_t> bonds_intact;
  std::vector<int64_t> fragments;     // number of bond-connected fragments (singletons included)
  std::vector<int64_t> largest_fragment;  // particles in the largest fragment
};

struct Deposit {  // one entry per mobile particle, ordered by id
  std::vector<int32_t> id;
  std::vector<double> x, z, radius;
  std::vector<double> z0;             // height at release (stratigraphy)
  std::vector<int32_t> fragment;      // fragment label (0..n_fragments-1)
  std::vector<int32_t> fragment_size; // particles in that fragment
  std::vector<uint8_t> displaced;     // moved more than displaced_ratio * R0 since release
  std::vector<uint8_t> main_mass;     // belongs to the main (largest contact) cluster
};

struct GrainSize {  // cumulative curve over displaced particles, by volume
  std::vector<double> s;              // fragment sizes present, ascending
  std::vector<double> F;              // volume fraction with fragment size <= s
};

struct RunResult {
  // outcome as the engine reported it ("at_rest", "stable", "max_time", "unstable", ...)
  std::string outcome;
  std::string failure;                // cause and fix when failed, else ""
  // which rule ended a collapse that came to an end: "rest" (the rms speed stayed below rest_velocity
  // for quiet_tff, docs/physics.md "At rest") or "standing" (no bond broke and no grain moved R0/2 for 10 quiet_tff:
  // a column that stands and rings); "" for a failed run, and for run files written before the field
  std::string ended_by;
  // geometry and scalars
  double L0 = 0, H0 = 0, a = 0, tau_ff = 0;
  double L_inf = 0, H_inf = 0, eta = 0;
  double phi = 0, eps_inf = 0;
  int64_t fragments = 0, largest_fragment = 0;
  int64_t bonds_made = 0, bonds_broken = 0, lost = 0;
  double t_end = 0;                   // simulated time at the end [s]
  uint64_t steps = 0, settle_steps = 0;
  double energy_initial = 0;          // total energy at release [J]
  double energy_closure = 0;          // max over samples |total(t) - total(0)| / E_p(0), E_p(0) = potential
                                      // energy at release (docs/measurements.md: never near zero)
  TimeSeries series;
  Deposit deposit;
  GrainSize grain;
};

}  // namespace talus
