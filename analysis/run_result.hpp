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
  std::vector<double> height;         // H(t): largest z + R over mobile particles [m]
  std::vector<double> phi;            // Phi(t) of the particles displaced so far (NaN while none is)
  std::vector<double> displaced;      // volume fraction of mobile particles displaced > displaced_ratio R0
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

// Every mobile grain at one instant (analysis/capture.hpp), one row per grain present, by permanent id.
// Output only: kept when snapshot_every_tff or snapshots is set; study writes it under /snapshots.
struct Snapshot {
  uint64_t step = 0;                  // collapse step (0 at release)
  double t = 0;                       // [s] since release
  std::vector<int32_t> id;
  std::vector<double> x, z;           // [m] centre
  std::vector<double> vx, vz;         // [m/s]
  std::vector<double> omega;          // [rad/s] spin about y
  std::vector<double> radius;         // [m]
  std::vector<double> z0;             // [m] height at release
  std::vector<int32_t> fragment;      // fragment label at this instant (0..n-1, by lowest id; not kept across snapshots)
  std::vector<int32_t> fragment_size; // particles in that fragment
  std::vector<int32_t> bonds;         // intact bonds of the grain
  std::vector<int32_t> bond_a, bond_b;  // the intact bonds: rows (into the arrays above) of their two grains, a < b
  // On request (snapshot_fields; engine/grain_stress.hpp), else empty: the net force of the grain's contacts
  // and bonds [N] and its contacts (snapshot_fields contacts or all); its Love-Weber stress [Pa], compression
  // positive (stress or all).
  std::vector<double> contact_fx, contact_fz;
  std::vector<int32_t> contacts;
  std::vector<double> stress_xx, stress_xz, stress_zz;
  // The immobile spheres of the floor and the walls (Kind Floor, LeftWall, RightWall), ascending id: in the
  // first snapshot only (they do not move); empty in the others and in snapshots of format 1 checkpoints.
  std::vector<double> wall_x, wall_z, wall_radius;
};

// The bonds that broke (analysis/capture.hpp): one entry per bond, in the order found, ties by ids. A bond
// is compared every crack_dt_tff, so it broke in (t_intact, t]. Output only (crack_dt_tff > 0).
struct CrackRecord {
  bool recorded = false;              // crack_dt_tff > 0
  double dt_check = 0;                // [s] between two comparisons
  int64_t bonds_at_release = 0;
  std::vector<double> t;              // [s] first comparison that found the bond broken
  std::vector<double> t_intact;       // [s] last comparison that found it intact
  std::vector<int32_t> a, b;          // its two grains' permanent ids, a < b
};

struct RunResult {
  // outcome as the engine reported it ("at_rest", "stable", "max_time", "unstable", ...)
  std::string outcome;
  std::string failure;                // cause and fix when failed, else ""
  // which rule ended a collapse that came to an end (engine/stop_rule.hpp, docs/stop_rule.md): "rest",
  // "settled", "standing" or "hold"; "" for a failed run (runs of engine revision <= 4 also show
  // "standing_on_average", and their "standing" was the old rule of that name)
  std::string ended_by;
  // hold_tff runs (measurement): when each stop rule would first have ended the run, "rule=t_tff;..."
  std::string rule_log;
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
  // output (analysis/capture.hpp), empty unless asked for
  std::vector<Snapshot> snapshots;
  CrackRecord cracks;
};

}  // namespace talus
