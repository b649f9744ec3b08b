// Velocity Verlet, split in its two half kicks around the force computation: both are here. The
// gather (engine/stepper.cpp) calls them fused, particle by particle, as it sums the step's forces:
// second_half_kick ends the step with the force just summed, and kick_and_pack starts the next step
// from the end-of-step velocity just computed, so that each particle's state is read and written once
// a step (a separate integrator loop would stream every particle's arrays again).
// The dashpot reads a whole-step velocity predicted as v(t) + dt a(t), not the half-step velocity
// LAMMPS uses: the half-step value makes the restitution first-order in dt (0.304 instead of 0.311
// for two free grains at dt = tau_c/100), the prediction makes it second order (test_collision.cpp).
// The tangential spring integrates the half-step velocities: they are the exact increments of the
// positions and angles over the step (a midpoint rule).
#pragma once
#include <cstdint>
#include <cstring>

#include "packed_particle.hpp"

namespace talus {

// Whole-step velocities and spin of one particle.
struct Velocities {
  double vx, vz, w;
};

// The second half kick of one particle at a step's end: its half-step velocities and spin (from its
// packed line `c`) kicked by the step's new force and torque.
inline Velocities second_half_kick(double h, const PackedParticle& c, double fx, double fz, double tq, double inv_m,
                                   double inv_i) {
  return {c.vx + h * fx * inv_m, c.vz + h * fz * inv_m, c.w + h * tq * inv_i};
}

// The angle's drift over a step, by the half-step spin. The angle is read by nothing in the step (a
// sphere's contacts do not depend on it), so it is kept a step behind the positions: the gather adds
// each step's drift as it commits the step.
inline double drifted_angle(double dt, double theta, const PackedParticle& c) { return theta + dt * c.w; }

// The first half kick and the drift of one particle, from its state at the end of a step (position,
// velocity, spin, force, torque), into its packed line for the next step's pair loop: position,
// half-step velocity, predicted whole-step velocity, half-step spin, radius. Returns the squared
// displacement since the last rebuild as its bit pattern (for d2 >= 0 the bits order like the
// numbers: an integer max is exact and vectorises).
inline uint64_t kick_and_pack(double dt, double h, double x, double z, double vx, double vz, double w, double fx,
                              double fz, double tq, double inv_m, double inv_i, double r, double x_ref, double z_ref,
                              PackedParticle& out) {
  const double ux = vx + dt * fx * inv_m, uz = vz + dt * fz * inv_m;
  const double vxh = vx + h * fx * inv_m, vzh = vz + h * fz * inv_m;
  const double wh = w + h * tq * inv_i;
  const double xn = x + dt * vxh, zn = z + dt * vzh;
  out = {xn, zn, vxh, vzh, ux, uz, wh, r};
  const double dx = xn - x_ref, dz = zn - z_ref;
  const double d2 = dx * dx + dz * dz;
  uint64_t bits;
  std::memcpy(&bits, &d2, sizeof bits);
  return bits;
}

}  // namespace talus
