// Velocity Verlet, split in its two half kicks around the force computation. The forces of
// a step are evaluated with the half-step velocities (as LAMMPS does), which is where the
// dashpot and the tangential spring read the relative velocity.
#include <omp.h>

#include <algorithm>

#include "simulation.hpp"

namespace talus {

double Simulation::integrate_first_half() {
  const double t0 = omp_get_wtime();
  const double dt = params_.dt(), h = 0.5 * dt;
  const std::size_t n = p_.size();
  Particles& p = p_;
  const double* xr = pairs_.x_ref().data();
  const double* zr = pairs_.z_ref().data();
  double maxd2 = 0;
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : maxd2)
  for (std::size_t k = 0; k < n; ++k) {
    p.vx[k] += h * p.fx[k] * p.inv_mass[k];
    p.vz[k] += h * p.fz[k] * p.inv_mass[k];
    p.omega[k] += h * p.torque[k] * p.inv_inertia[k];
    p.x[k] += dt * p.vx[k];
    p.z[k] += dt * p.vz[k];
    p.theta[k] += dt * p.omega[k];
    const double dx = p.x[k] - xr[k], dz = p.z[k] - zr[k];
    maxd2 = std::max(maxd2, dx * dx + dz * dz);
  }
  timers_.integrate += omp_get_wtime() - t0;
  return maxd2;
}

void Simulation::integrate_second_half() {
  const double t0 = omp_get_wtime();
  const double h = 0.5 * params_.dt();
  const std::size_t n = p_.size();
  Particles& p = p_;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::size_t k = 0; k < n; ++k) {
    p.vx[k] += h * p.fx[k] * p.inv_mass[k];
    p.vz[k] += h * p.fz[k] * p.inv_mass[k];
    p.omega[k] += h * p.torque[k] * p.inv_inertia[k];
  }
  timers_.integrate += omp_get_wtime() - t0;
}

}  // namespace talus
