// Particle state in structure-of-arrays form. Index k is a particle's current slot, which
// changes when the neighbour list reorders particles along the bins for memory locality;
// id[k] is its permanent identity (0..n-1 in creation order: mobile particles first).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace talus {

enum class Kind : uint8_t {
  Mobile = 0,     // a grain of the column
  Floor = 1,      // immobile sphere of the floor
  LeftWall = 2,   // immobile sphere of the left wall (stays)
  RightWall = 3,  // immobile sphere of the right wall (removed at release)
  Lost = 4,       // was mobile, fell off the floor's end: frozen, excluded from everything
};

// Keeps the slots k of v with keep[k] (keep covers at least v's slots), in order: what compact does
// to every per-particle array, and what the neighbour list does to its own per-slot arrays.
template <class T>
void keep_slots(std::vector<T>& v, const std::vector<uint8_t>& keep) {
  std::size_t w = 0;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (keep[k]) v[w++] = v[k];
  v.resize(w);
}

struct Particles {
  // dynamic state (SI units; x horizontal, z up, rotation about y)
  std::vector<double> x, z, vx, vz, theta, omega;
  std::vector<double> fx, fz, torque;  // forces of the current step (gravity included)
  // Velocities predicted at the end of the step, v(t) + dt a(t): what the dashpot reads, so
  // that damping sees whole-step velocities to second order. (The tangential spring integrates
  // the half-step velocities, which are exactly the positions' increments.)
  std::vector<double> vx_pred, vz_pred;
  // properties
  std::vector<double> radius, mass, inv_mass, inv_inertia;  // inv_* are 0 for immobile particles
  std::vector<double> x0, z0;          // position at release (displacement, stratigraphy)
  std::vector<Kind> kind;
  std::vector<int32_t> id;             // permanent identity

  std::size_t size() const { return x.size(); }
  bool mobile(std::size_t k) const { return kind[k] == Kind::Mobile; }

  // Appends one particle at rest; immobile kinds get inv_mass = inv_inertia = 0.
  void add(double x0, double zpos, double r, double density, Kind k);
  // Keeps slots where keep[k] != 0, in order (ids are kept, not renumbered).
  void compact(const std::vector<uint8_t>& keep);
  // new slot k holds old slot order[k].
  void permute(const std::vector<int32_t>& order);
  // At a whole step the predicted velocities are the velocities.
  void reset_prediction() { vx_pred = vx, vz_pred = vz; }
};

}  // namespace talus
