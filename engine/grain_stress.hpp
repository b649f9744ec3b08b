// Per-grain contact forces and stress (docs/physics.md, "Grain stress and contact forces"): a diagnostic
// pass that evaluates every listed pair's force again from the present state (positions, velocities and
// each pair's stored history: its tangential spring, or the paper law's last tangential force, and its bond
// flag) and changes nothing. It reads no array of the stepper's, so the run's bits are the same whether or
// not it is called, and it stays right whatever the kernel keeps per pair.
//
// Conventions (stated once here and in docs/physics.md):
//   - the force of a pair is the contact law's (engine/contact_law.hpp): normal spring-dashpot, tangential
//     force, bond pull; the dashpot reads the present whole-step velocities, where the step read a prediction
//     of them, v + dt a at the half step (they differ by dt/2 times the change of acceleration over a step);
//   - every pair counts: grain-grain contacts, contacts with the immobile spheres of the walls and the floor,
//     and intact bonds (which pull across a gap); gravity does not;
//   - the stress is Love-Weber's, sigma_i = -(1/V_i) sum_c l_c (x) f_c: f_c the force on grain i at contact c,
//     l_c the branch from i's centre to the contact point, taken on the line of centres in the middle of the
//     overlap (or of a bond's gap): |l_c| = (d + R_i - R_j) / 2, so that the two branches of a pair add up
//     to the distance d of the centres and sum_i V_i sigma_i is the virial of the pair forces;
//   - V_i is the sphere's volume 4/3 pi R_i^3 (the grains are spheres: their masses are sphere masses), so
//     sigma_i is the mean stress inside the solid grain [Pa];
//   - compression is positive (soil mechanics; LAMMPS's stress/atom and YADE's bodyStressTensors take
//     tension positive);
//   - the motion is in the x-z plane, so the tensor has three components: xx, zz and xz, the symmetric part
//     (l (x) f is not symmetric while a grain's contacts exert a torque on it; sigma_xz is its mean with zx).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "contact_law.hpp"
#include "pair_list.hpp"
#include "params.hpp"
#include "particles.hpp"

namespace talus {

class Simulation;

// The force one pair exerts in the present state, on its first particle i (on j it is the opposite), and
// where: n from i to j, the distance d of the centres and the branch length of i, |l_i| (that of j is
// d - |l_i|).
struct PairForce {
  double fx = 0, fz = 0;  // [N] on i
  double nx = 0, nz = 0;  // unit vector from i to j
  double d = 0;           // [m] centre distance
  double branch_i = 0;    // [m] |l_i| = (d + R_i - R_j) / 2
  bool touching = false;  // overlap > 0 (a contact, whether or not bonded)
};

// Pair q of `pairs`, evaluated again from the present state of `p` (nothing changes). `law` is the
// tangential law in force: under the spring the tangential force is k_t xi; under the paper's law, which
// keeps no spring, the pair's stored last tangential force (PairList::last_force).
PairForce present_pair_force(const Particles& p, const PairList& pairs, const Params& params, TangentialLaw law,
                             std::size_t q);

// Per slot of Particles. The immobile spheres of the walls and the floor have theirs too (the wall's share of
// each contact), so that sum_k V_k sigma_k over every slot is the virial of the pair forces,
// -sum_pairs (r_j - r_i) (x) f_i; a lost grain, in no pair, has none.
struct GrainLoads {
  std::vector<double> fx, fz;         // [N] the sum of its pair forces: contacts and bonds, without gravity
  std::vector<int32_t> contacts;      // its touching partners (grains, wall and floor spheres): coordination
  std::vector<double> sxx, sxz, szz;  // [Pa] Love-Weber stress, compression positive, xz symmetrised
};

// The loads of every grain of `p` from its listed pairs (the law as above).
GrainLoads grain_loads(const Particles& p, const PairList& pairs, const Params& params, TangentialLaw law);
// The same for a simulation's present state, with the tangential law it is running under.
GrainLoads grain_loads(const Simulation& sim);

// The in-plane invariants of a stress (xx, xz, zz): the mean normal stress (sxx + szz) / 2 (compression
// positive) and the shear stress sqrt(((sxx - szz) / 2)^2 + sxz^2), the radius of Mohr's circle, which is
// sqrt(J2) of the in-plane deviator.
inline double in_plane_pressure(double sxx, double szz) { return 0.5 * (sxx + szz); }
inline double in_plane_shear(double sxx, double sxz, double szz) { return std::hypot(0.5 * (sxx - szz), sxz); }

}  // namespace talus
