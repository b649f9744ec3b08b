// The deposit's cumulative grain-size curve F(s) and the degree of fragmentation Phi = A/A0
// (docs/measurements.md, paper §4.2 and eq. 9, after Hardin 1985).
//
// THE AXIS CONVENTION (the one place it is fixed; docs/measurements.md repeats it):
//   * the size axis is u = ln s, natural logarithm (Phi is a ratio of areas, so the base cancels);
//   * F is the right-continuous step function F(s) = (volume of counted particles whose fragment
//     has size <= s) / (volume of all counted particles); it is 0 below the smallest size present
//     and 1 from the largest size present on;
//   * A = integral of F(s) d(ln s) over s in [1, N], N the number of mobile particles (the largest
//     fragment possible); A0 = the same integral for F == 1 (every fragment fine) = ln N.
//   So Phi = 1 when every counted particle is fine and Phi = 0 when they all belong to one
//   fragment of size N. The curve is not interpolated between the sizes present: F is exactly the
//   fraction "with size <= s", which is what a sieve of mesh s would measure.
#pragma once
#include <cstdint>
#include <span>

#include "analysis/run_result.hpp"

namespace talus {

// The size axis of F(s) and Phi.
double size_axis(double s);

// F(s) over the particles with counted[i] != 0, each weighing its own volume 4/3 pi R^3 and
// carrying the size of its fragment (fragment_size[i] >= 1). Sizes ascending, distinct; the last
// F is exactly 1. Empty when nothing is counted.
GrainSize grain_size_curve(std::span<const double> radius, std::span<const int32_t> fragment_size,
                           std::span<const uint8_t> counted);

// A = integral of F d(ln s) over [1, N] (see above). Throws std::invalid_argument if a size is
// below 1 or above N.
double grain_size_area(const GrainSize& curve, int64_t N);

// Phi = A / A0 with A0 = ln N.
//   * NaN when the curve is empty (no particle was displaced: the deposit has no grain sizes);
//   * 1 when N == 1 (A = A0 = 0: the only possible fragment is a unit particle, i.e. all fine).
double fragmentation_degree(const GrainSize& curve, int64_t N);

}  // namespace talus
