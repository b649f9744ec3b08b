// The per-pair force law of docs/physics.md ("Contact law"), as pure math on one pair: normal spring-dashpot
// (not clamped, so that the restitution formula A6 holds), Cundall-Strack tangential spring
// with Coulomb cap, and the constant-force tensile bond with irreversible breaking.
// Conventions: n points from i to j, t = (-n_z, n_x); the force on i is (fn_i n + ft t),
// on j its opposite; the torque on each particle is -R * ft (its lever arm R n times ft t).
#pragma once
#include <cmath>
#include <cstdint>

namespace talus {

struct ContactConstants {
  double kn, kt, gamma, mu;  // contact
  double bond_force, rc;     // C and R_c
  double dt;
  double inv_kt;             // 1/kt (0 when kt = 0): the hot loop multiplies, never divides by kt
};

struct PairOutcome {
  double fx = 0, fz = 0;     // force on i [N]
  double ft = 0;             // tangential force along t on i [N]
  double dissipated = 0;     // energy dissipated in this step [J]
  double broken = 0;         // bond potential released if the bond broke this step [J]
  double overlap = 0;        // max(0, R_i + R_j - d) [m]
};

// dx, dz: r_j - r_i; dvx, dvz: v_j - v_i at the half step (for the tangential spring);
// dux, duz: v_j - v_i predicted at the whole step (for the dashpot); wi, wj: angular
// velocities about y at the half step. xi (tangential spring) and bonded are the pair's
// state, updated in place.
inline PairOutcome pair_interaction(const ContactConstants& c, double dx, double dz, double dvx, double dvz,
                                    double dux, double duz, double ri, double rj, double wi, double wj, double& xi,
                                    uint8_t& bonded) {
  // Written without branches (every case computed, then selected) so that the compiler can run
  // eight pairs at once in the vector units; each selected value is the one the case needs.
  const double d2 = dx * dx + dz * dz, rsum = ri + rj;
  const bool bond = bonded != 0;
  const bool touching = d2 < rsum * rsum;
  const double d = std::sqrt(d2);
  const double gap = d - rsum;
  const double inv_d = 1.0 / d;
  const double nx = dx * inv_d, nz = dz * inv_d;
  // bond: holds while gap <= R_c; beyond, broken for good, releasing its potential C*gap as heat
  const bool breaks = bond & (gap > c.rc);  // & not &&: no short-circuit branch
  const bool holds = bond & !breaks;
  // normal spring-dashpot on the overlap delta = -gap (touching only)
  const double vn = dux * nx + duz * nz;  // d|r_j - r_i|/dt = -d(delta)/dt
  const double fn = c.kn * (-gap) - c.gamma * vn;  // repulsive magnitude, may be < 0 (not clamped)
  // tangential spring: sliding velocity of the contact point of j relative to i, along t
  const double tx = -nz, tz = nx;
  const double vt = dvx * tx + dvz * tz + wi * ri + wj * rj;
  const double xi0 = xi;
  const double xi_trial = xi0 + vt * c.dt;
  const double cap = c.mu * std::max(fn, 0.0);
  const bool slides = std::fabs(c.kt * xi_trial) > cap;  // rescale the spring to the Coulomb cap
  const double xi_c = slides ? std::copysign(cap * c.inv_kt, xi_trial) : xi_trial;
  const double ft_c = c.kt * xi_c;
  // Heat while touching: the dashpot, and for sliding the midpoint work of the tangential force
  // minus what the spring stored (zero while sticking). A contact that ends releases its spring.
  const double heat_slide = 0.5 * (c.kt * xi0 + ft_c) * vt * c.dt - 0.5 * c.kt * (xi_c * xi_c - xi0 * xi0);
  const double heat_touch = c.gamma * vn * vn * c.dt + (slides ? heat_slide : 0.0);
  const double heat_apart = 0.5 * c.kt * xi0 * xi0;

  const double ft = touching ? ft_c : 0.0;
  const double fn_i = (holds ? c.bond_force : 0.0) - (touching ? fn : 0.0);  // on i along n
  PairOutcome out;
  out.fx = fn_i * nx + ft * tx;
  out.fz = fn_i * nz + ft * tz;
  out.ft = ft;
  out.dissipated = touching ? heat_touch : heat_apart;
  out.broken = breaks ? c.bond_force * gap : 0.0;
  out.overlap = touching ? -gap : 0.0;
  xi = touching ? xi_c : 0.0;
  bonded = holds;
  return out;
}

}  // namespace talus
