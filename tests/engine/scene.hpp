// Hand-made scenes for the engine tests: a few particles placed by hand, stepped freely.
#pragma once
#include <cmath>

#include "engine/simulation.hpp"

namespace talus::test {

// Paper defaults without gravity, so that a pair's collision is the only thing that happens.
inline Params no_gravity(double dt_factor = 0.01) {
  Params p;
  p.gravity = 0.0;
  p.dt_factor = dt_factor;
  return p;
}

inline double gap(const Simulation& s, int a, int b) {
  const Particles& p = s.particles();
  int ia = -1, ib = -1;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.id[k] == a) ia = int(k);
    if (p.id[k] == b) ib = int(k);
  }
  return std::hypot(p.x[ib] - p.x[ia], p.z[ib] - p.z[ia]) - p.radius[ia] - p.radius[ib];
}

inline int slot_of(const Simulation& s, int id) {
  const Particles& p = s.particles();
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.id[k] == id) return int(k);
  return -1;
}

}  // namespace talus::test
