// Velocity Verlet, split in its two half kicks around the force computation (the second half
// kick is fused into the force gather, engine/forces.cpp). The dashpot reads
// a whole-step velocity predicted as v(t) + dt a(t), not the half-step velocity LAMMPS uses:
// the half-step value makes the restitution first-order in dt (0.304 instead of 0.311 for two
// free grains at dt = tau_c/100), the prediction makes it second order (test_collision.cpp).
// The tangential spring integrates the half-step velocities: they are the exact increments of
// the positions and angles over the step (a midpoint rule).
#include <omp.h>

#include <cstdint>
#include <cstring>

#include "simulation.hpp"

namespace talus {

namespace {
// Particles lo..end, as a free function with __restrict arguments so that the compiler vectorises it.
// It also packs each particle's line for this step's pair loop (engine/pair_staging.hpp) from the values
// it has just computed: the force loop then needs no pass of its own to pack. The displacement maximum
// is taken over the bit patterns of d2 >= 0, which order like the numbers: an integer max vectorises, a
// floating-point one does not without -ffast-math. Exact either way.
uint64_t first_half_range(double dt, double* __restrict x, double* __restrict z, double* __restrict theta,
                          double* __restrict vx, double* __restrict vz, double* __restrict w,
                          double* __restrict ux, double* __restrict uz, const double* __restrict fx,
                          const double* __restrict fz, const double* __restrict tq, const double* __restrict inv_m,
                          const double* __restrict inv_i, const double* __restrict xr, const double* __restrict zr,
                          const double* __restrict r, PackedParticle* __restrict pk, std::size_t lo, std::size_t end) {
  const double h = 0.5 * dt;
  uint64_t m = 0;
  for (std::size_t k = lo; k < end; ++k) {
    const double uxk = vx[k] + dt * fx[k] * inv_m[k];
    const double uzk = vz[k] + dt * fz[k] * inv_m[k];
    ux[k] = uxk, uz[k] = uzk;
    const double vxk = vx[k] + h * fx[k] * inv_m[k];
    const double vzk = vz[k] + h * fz[k] * inv_m[k];
    const double wk = w[k] + h * tq[k] * inv_i[k];
    vx[k] = vxk, vz[k] = vzk, w[k] = wk;
    const double xk = x[k] + dt * vxk, zk = z[k] + dt * vzk;
    x[k] = xk, z[k] = zk;
    theta[k] += dt * wk;
    pk[k] = {xk, zk, vxk, vzk, uxk, uzk, wk, r[k]};
    const double dx = xk - xr[k], dz = zk - zr[k];
    const double d2 = dx * dx + dz * dz;  // squared displacement since the last rebuild
    uint64_t bits;
    std::memcpy(&bits, &d2, sizeof bits);
    m = bits > m ? bits : m;
  }
  return m;
}
}  // namespace

double Simulation::integrate_first_half() {
  const double t0 = omp_get_wtime();
  const double dt = params_.dt();
  Particles& p = p_;
  const std::size_t n = p.size();
  packed_.resize(n);
  auto range = [&](std::size_t lo, std::size_t end) {
    return first_half_range(dt, p.x.data(), p.z.data(), p.theta.data(), p.vx.data(), p.vz.data(), p.omega.data(),
                            p.vx_pred.data(), p.vz_pred.data(), p.fx.data(), p.fz.data(), p.torque.data(),
                            p.inv_mass.data(), p.inv_inertia.data(), pairs_.x_ref().data(), pairs_.z_ref().data(),
                            p.radius.data(), packed_.data(), lo, end);
  };
  uint64_t m = 0;
  if (threads_ > 1) {
    // the particles each thread gathered last step (their forces are in its cache), else its share
    const bool same = split_k_.size() == static_cast<std::size_t>(threads_) + 1 && split_k_.back() == int32_t(n);
#pragma omp parallel num_threads(threads_) reduction(max : m)
    {
      const int t = omp_get_thread_num();
      if (omp_get_num_threads() == threads_) {
        const double a = omp_get_wtime();
        const std::size_t lo = same ? split_k_[t] : balance_.begin(t, n);
        const std::size_t hi = same ? split_k_[t + 1] : balance_.begin(t + 1, n);
        m = range(lo, hi);  // exact for any split: an integer max
        const double busy = omp_get_wtime() - a;
        balance_.note(t, busy);
        timers_.thread[t].kick += busy;
      } else if (t == 0) {  // a smaller team than asked (OMP_DYNAMIC, OMP_THREAD_LIMIT)
        m = range(0, n);
      }
    }
  } else {
    m = range(0, n);
    timers_.thread[0].kick += omp_get_wtime() - t0;
  }
  double maxd2;
  std::memcpy(&maxd2, &m, sizeof maxd2);
  timers_.integrate += omp_get_wtime() - t0;
  return maxd2;
}

}  // namespace talus
