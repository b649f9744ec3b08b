#include "grain_stress.hpp"

#include <numbers>

#include "simulation.hpp"

namespace talus {

PairForce present_pair_force(const Particles& p, const PairList& pairs, const Params& params, TangentialLaw law,
                             std::size_t q) {
  const int32_t i = pairs.first()[q], j = pairs.second()[q];
  const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
  const double ri = p.radius[i], rj = p.radius[j];
  PairForce f;
  const double d2 = dx * dx + dz * dz, rsum = ri + rj;
  f.d = std::sqrt(d2);
  const double inv_d = 1.0 / f.d;  // as the law computes n: the same bits from the same velocities
  f.nx = dx * inv_d, f.nz = dz * inv_d;
  f.branch_i = 0.5 * (f.d + ri - rj);
  f.touching = d2 < rsum * rsum;  // as the law tests it
  const bool bonded = pairs.bonded()[q] != 0;
  // the normal force as the law's: k_n delta - gamma dd/dt, repulsive, not clamped; the bond's constant pull
  const double vn = (p.vx[j] - p.vx[i]) * f.nx + (p.vz[j] - p.vz[i]) * f.nz;
  const double fn = params.kn * (rsum - f.d) - params.gamma() * vn;
  double ft = 0;
  if (f.touching)
    ft = law == TangentialLaw::Paper ? pairs.last_force()[2 * q] : params.kt() * pairs.spring()[q];
  const double fn_i = (bonded ? params.bond_force() : 0.0) - (f.touching ? fn : 0.0);  // on i along n
  const double tx = -f.nz, tz = f.nx;
  f.fx = fn_i * f.nx + ft * tx;
  f.fz = fn_i * f.nz + ft * tz;
  return f;
}

namespace {

// Adds the pair's force on grain k (sign +1: it is the pair's i; -1: its j, which receives the opposite)
// and its branch -(1/V) l (x) f, l = s |l| n from k's centre, to k's loads.
void add_to_grain(GrainLoads& g, std::size_t k, const PairForce& f, double sign, double branch) {
  const double fx = sign * f.fx, fz = sign * f.fz;
  const double lx = sign * branch * f.nx, lz = sign * branch * f.nz;
  g.fx[k] += fx, g.fz[k] += fz;
  g.contacts[k] += f.touching ? 1 : 0;
  g.sxx[k] -= lx * fx, g.szz[k] -= lz * fz;
  g.sxz[k] -= 0.5 * (lx * fz + lz * fx);
}

}  // namespace

GrainLoads grain_loads(const Particles& p, const PairList& pairs, const Params& params, TangentialLaw law) {
  const std::size_t n = p.size();
  GrainLoads g;
  g.fx.assign(n, 0.0), g.fz.assign(n, 0.0), g.contacts.assign(n, 0);
  g.sxx.assign(n, 0.0), g.sxz.assign(n, 0.0), g.szz.assign(n, 0.0);
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const bool bonded = pairs.bonded()[q] != 0;
    const auto i = static_cast<std::size_t>(pairs.first()[q]), j = static_cast<std::size_t>(pairs.second()[q]);
    const double rsum = p.radius[i] + p.radius[j];
    const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
    if (!bonded && dx * dx + dz * dz >= rsum * rsum) continue;  // exerts nothing (the common case: skip it)
    const PairForce f = present_pair_force(p, pairs, params, law, q);
    add_to_grain(g, i, f, +1.0, f.branch_i);
    add_to_grain(g, j, f, -1.0, f.d - f.branch_i);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double r = p.radius[k], inv_v = 1.0 / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    g.sxx[k] *= inv_v, g.sxz[k] *= inv_v, g.szz[k] *= inv_v;
  }
  return g;
}

GrainLoads grain_loads(const Simulation& sim) {
  const bool paper = sim.model_in_force() && sim.params().tangential_law == kPaperLaw;
  return grain_loads(sim.particles(), sim.pairs(), sim.params(),
                     paper ? TangentialLaw::Paper : TangentialLaw::Spring);
}

}  // namespace talus
