// The per-pair force law of DESIGN §2, as pure math on one pair: normal spring-dashpot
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
  bool broke = false;
};

// dx, dz: r_j - r_i; dvx, dvz: v_j - v_i at the half step (for the tangential spring);
// dux, duz: v_j - v_i predicted at the whole step (for the dashpot); wi, wj: angular
// velocities about y at the half step. xi (tangential spring) and bonded are the pair's
// state, updated in place.
inline PairOutcome pair_interaction(const ContactConstants& c, double dx, double dz, double dvx, double dvz,
                                    double dux, double duz, double ri, double rj, double wi, double wj, double& xi,
                                    uint8_t& bonded) {
  PairOutcome out;
  const double d2 = dx * dx + dz * dz, rsum = ri + rj;
  if (!bonded && d2 >= rsum * rsum) {  // apart, not bonded: no square root needed
    if (xi != 0.0) out.dissipated = 0.5 * c.kt * xi * xi, xi = 0.0;
    return out;
  }
  const double d = std::sqrt(d2);
  const double gap = d - rsum;
  const double inv_d = 1.0 / d;
  const double nx = dx * inv_d, nz = dz * inv_d;
  double fn_i = 0.0;  // force on i along n (positive: towards j)
  if (bonded) {
    if (gap > c.rc) {  // broken for good: its potential C*gap is released as heat
      bonded = 0;
      out.broke = true;
      out.broken = c.bond_force * gap;
    } else {
      fn_i += c.bond_force;
    }
  }
  if (gap < 0.0) {
    const double delta = -gap;
    const double vn = dux * nx + duz * nz;        // d|r_j - r_i|/dt = -d(delta)/dt
    const double fn = c.kn * delta - c.gamma * vn;  // repulsive magnitude, may be < 0 (not clamped)
    fn_i -= fn;
    out.overlap = delta;
    out.dissipated += c.gamma * vn * vn * c.dt;
    // tangential spring: sliding velocity of the contact point of j relative to i, along t
    const double tx = -nz, tz = nx;
    const double vt = dvx * tx + dvz * tz + wi * ri + wj * rj;
    const double ft_old = c.kt * xi;
    xi += vt * c.dt;
    const double cap = c.mu * (fn > 0.0 ? fn : 0.0);
    double ft = c.kt * xi;
    if (std::fabs(ft) > cap) {  // sliding: rescale the spring to the Coulomb cap
      const double xi_old = ft_old * c.inv_kt;
      xi = std::copysign(cap * c.inv_kt, xi);
      ft = c.kt * xi;
      // Heat = work of the tangential force on the sliding (midpoint rule, exact for a
      // stuck spring) minus what the spring stored: zero while sticking, cap*|vt|*dt sliding.
      out.dissipated += 0.5 * (ft_old + ft) * vt * c.dt - 0.5 * c.kt * (xi * xi - xi_old * xi_old);
    }
    out.ft = ft;
    out.fx = fn_i * nx + ft * tx;
    out.fz = fn_i * nz + ft * tz;
  } else {
    if (xi != 0.0) out.dissipated += 0.5 * c.kt * xi * xi, xi = 0.0;
    out.fx = fn_i * nx;
    out.fz = fn_i * nz;
  }
  return out;
}

}  // namespace talus
