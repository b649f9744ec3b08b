// Fragments: connected components of intact bonds among mobile particles (docs/measurements.md, paper §3.3).
// A fragment's size s is its number of particles; a fine fragment is a single particle (s = 1),
// the unit below which the model cannot fragment.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/clusters.hpp"

namespace talus {

struct FragmentStats {
  int64_t count = 0;          // fragments, fine ones included
  int64_t largest = 0;        // particles in the largest fragment
  double fine_fraction = 0;   // eps = volume of fine fragments / volume of all members; NaN if none
};

// `fragments` are the bond clusters of the mobile particles. Volumes are those of spheres,
// 4/3 pi R^3 (the particles are spheres in a monolayer; the constant cancels in eps).
FragmentStats fragment_stats(std::span<const double> radius, const Clusters& fragments);

// Per index, the size of the fragment it belongs to (0 for a non-member).
std::vector<int32_t> fragment_size_of(const Clusters& fragments);

// Volume of a sphere of radius r [m^3].
inline double sphere_volume(double r) { return 4.0 / 3.0 * 3.14159265358979323846 * r * r * r; }

}  // namespace talus
