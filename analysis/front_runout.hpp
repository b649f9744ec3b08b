// The front of the avalanche, its runout and the deposit's height (docs/measurements.md, paper §3.1).
// Lengths in metres; x is measured from the left wall's inner face (x = 0), z from the floor's
// top (z = 0), which is where the engine puts them.
#pragma once
#include <cstdint>
#include <span>

#include "analysis/clusters.hpp"

namespace talus {

// The main mass is the largest contact cluster; `contacts` must be the contact clusters of the
// mobile particles only, so walls and floor never take part. A tie goes to the cluster holding the
// smallest tie_key (pass the permanent ids, so that the choice does not depend on the engine's slot
// order); with no tie_key, to the smaller label.
struct MainMass {
  int32_t label = Clusters::kNone;  // its label in `contacts`, kNone when there are no members
  int64_t size = 0;                 // particles in it
  double front = 0;                 // x_f = max(x_i + R_i) over it [m]; NaN when there is none
};
MainMass main_mass(std::span<const double> x, std::span<const double> radius, const Clusters& contacts,
                   std::span<const int32_t> tie_key = {});

// max(x_i + R_i) over the members of cluster `label` [m]; NaN if it has no member.
double cluster_front(std::span<const double> x, std::span<const double> radius, const Clusters& clusters,
                     int32_t label);

// H = max(z_i + R_i) over the members [m]; NaN when there is none.
double deposit_height(std::span<const double> z, std::span<const double> radius, std::span<const uint8_t> member);

// eta = (L_inf - L0) / L0, the normalised runout.
double normalised_runout(double L_inf, double L0);

}  // namespace talus
