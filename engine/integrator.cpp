// Velocity Verlet, split in its two half kicks around the force computation (the second half
// kick is fused into the force gather, engine/forces.cpp). The dashpot reads
// a whole-step velocity predicted as v(t) + dt a(t), not the half-step velocity LAMMPS uses:
// the half-step value makes the restitution first-order in dt (0.304 instead of 0.311 for two
// free grains at dt = tau_c/100), the prediction makes it second order (test_collision.cpp).
// The tangential spring integrates the half-step velocities: they are the exact increments of
// the positions and angles over the step (a midpoint rule).
#include <omp.h>

#include "parallel.hpp"
#include "simulation.hpp"

namespace talus {

double Simulation::integrate_first_half() {
  const double t0 = omp_get_wtime();
  const double dt = params_.dt(), h = 0.5 * dt;
  Particles& p = p_;
  const double* xr = pairs_.x_ref().data();
  const double* zr = pairs_.z_ref().data();
  const double maxd2 = parallel_max(threads_, p.size(), [&](std::size_t k) {
    p.vx_pred[k] = p.vx[k] + dt * p.fx[k] * p.inv_mass[k];
    p.vz_pred[k] = p.vz[k] + dt * p.fz[k] * p.inv_mass[k];
    p.vx[k] += h * p.fx[k] * p.inv_mass[k];
    p.vz[k] += h * p.fz[k] * p.inv_mass[k];
    p.omega[k] += h * p.torque[k] * p.inv_inertia[k];
    p.x[k] += dt * p.vx[k];
    p.z[k] += dt * p.vz[k];
    p.theta[k] += dt * p.omega[k];
    const double dx = p.x[k] - xr[k], dz = p.z[k] - zr[k];
    return dx * dx + dz * dz;  // squared displacement since the last rebuild
  });
  timers_.integrate += omp_get_wtime() - t0;
  return maxd2;
}

}  // namespace talus
