// The per-pair force law of docs/physics.md ("Contact law"), as pure math on one pair: normal spring-dashpot
// (not clamped, so that the restitution formula A6 holds), Cundall-Strack tangential spring
// with Coulomb cap (or the paper's eqs. 2-3 read literally, and the cap on the net force: the model
// choices), and the constant-force tensile bond with irreversible breaking.
// Conventions: n points from i to j, t = (-n_z, n_x); the force on i is (fn_i n + ft t),
// on j its opposite; the torque on each particle is -R * ft (its lever arm R n times ft t).
#pragma once
#include <algorithm>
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

// The model choices of docs/physics.md ("Model choices"), fixed at compile time: each combination is its
// own instance of the law, chosen once per block of pairs (engine/stepper.cpp), never per pair.
enum class TangentialLaw : uint8_t { Spring = 0, Paper = 1 };  // Cundall-Strack, or eqs. 2-3 read literally
enum class FrictionCap : uint8_t { Contact = 0, Net = 1 };     // mu max(fn, 0), or mu max(fn - C, 0) if bonded

// dx, dz: r_j - r_i; dvx, dvz: v_j - v_i at the half step (for the tangential spring);
// dux, duz: v_j - v_i predicted at the whole step (for the dashpot); wi, wj: angular
// velocities about y at the half step. xi (tangential spring; under the paper's law the slip length u_t),
// last (the paper's law only: the tangential and dashpot forces of the last step, for their work) and
// bonded are the pair's state, updated in place.
template <TangentialLaw Law, FrictionCap Cap>
inline PairOutcome pair_law(const ContactConstants& c, double dx, double dz, double dvx, double dvz, double dux,
                            double duz, double ri, double rj, double wi, double wj, double& xi, double* last,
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
  // tangential: sliding velocity of the contact point of j relative to i, along t
  const double tx = -nz, tz = nx;
  const double vt = dvx * tx + dvz * tz + wi * ri + wj * rj;
  const double xi0 = xi;
  // the Coulomb cap: on the contact force, or on the net normal force of a bonded pair (contact minus pull)
  const double fn_cap = Cap == FrictionCap::Net ? fn - (holds ? c.bond_force : 0.0) : fn;
  const double cap = c.mu * std::max(fn_cap, 0.0);
  double ft_c, heat_touch, heat_apart, xi_c;
  if constexpr (Law == TangentialLaw::Spring) {
    const double xi_trial = xi0 + vt * c.dt;
    const bool slides = std::fabs(c.kt * xi_trial) > cap;  // rescale the spring to the Coulomb cap
    xi_c = slides ? std::copysign(cap * c.inv_kt, xi_trial) : xi_trial;
    ft_c = c.kt * xi_c;
    // Heat while touching: the dashpot, and for sliding the midpoint work of the tangential force
    // minus what the spring stored (zero while sticking). A contact that ends releases its spring.
    const double heat_slide = 0.5 * (c.kt * xi0 + ft_c) * vt * c.dt - 0.5 * c.kt * (xi_c * xi_c - xi0 * xi0);
    heat_touch = c.gamma * vn * vn * c.dt + (slides ? heat_slide : 0.0);
    heat_apart = 0.5 * c.kt * xi0 * xi0;
  } else {
    // eqs. 2-3 read literally: magnitude min(k_t u_t, cap) with u_t the length slid since the contact began,
    // along the present slip (none when vt = 0). Nothing is stored, so the force's work is all heat: its
    // midpoint over the step's slip vt dt (the work velocity Verlet does, as for the spring), also in the
    // step that ends the contact (whose force is then 0). The force flips with the slip from step to step
    // (it has no static friction), so the grains zig-zag by dt^2 a and the predicted velocity the dashpot
    // reads swings by dt a: the dashpot's heat is likewise the midpoint of its force over the step's normal
    // displacement (the half-step speed), not gamma vn^2 dt, which counts that swing as heat never lost.
    // last[0] is the tangential force of the last step, last[1] its dashpot force gamma vn.
    const double u = xi0 + std::fabs(vt) * c.dt;
    const double mag = std::min(c.kt * u, cap);
    const double sgn = vt > 0.0 ? 1.0 : (vt < 0.0 ? -1.0 : 0.0);
    const double vn_half = dvx * nx + dvz * nz;
    const double fd = c.gamma * vn;
    xi_c = u;
    ft_c = mag * sgn;
    heat_touch = 0.5 * (last[1] + fd) * vn_half * c.dt + 0.5 * (last[0] + ft_c) * vt * c.dt;
    heat_apart = 0.5 * last[1] * vn_half * c.dt + 0.5 * last[0] * vt * c.dt;
  }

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
  if constexpr (Law == TangentialLaw::Paper) last[0] = ft, last[1] = touching ? c.gamma * vn : 0.0;
  bonded = holds;
  return out;
}

// The default model (the spring and the contact cap): the law as every run before the model choices ran it.
inline PairOutcome pair_interaction(const ContactConstants& c, double dx, double dz, double dvx, double dvz,
                                    double dux, double duz, double ri, double rj, double wi, double wj, double& xi,
                                    uint8_t& bonded) {
  return pair_law<TangentialLaw::Spring, FrictionCap::Contact>(c, dx, dz, dvx, dvz, dux, duz, ri, rj, wi, wj, xi,
                                                                nullptr, bonded);
}

}  // namespace talus
