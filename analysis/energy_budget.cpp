#include "analysis/energy_budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace talus {

double energy_total(const TimeSeries& s, std::size_t k) {
  return s.kinetic[k] + s.potential[k] + s.elastic[k] + s.bond[k] + s.dissipated[k] + s.broken[k];
}

EnergyBudget energy_budget(const TimeSeries& s) {
  const std::size_t n = s.kinetic.size();
  if (s.potential.size() != n || s.elastic.size() != n || s.bond.size() != n || s.dissipated.size() != n ||
      s.broken.size() != n)
    throw std::invalid_argument("energy_budget: the energy series differ in length");
  EnergyBudget b;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (n == 0) {
    b.initial_total = b.reference = b.closure = nan;
    return b;
  }
  b.initial_total = energy_total(s, 0);
  b.reference = s.potential[0];
  if (b.reference == 0) {
    b.closure = nan;
    return b;
  }
  double worst = 0;
  for (std::size_t k = 0; k < n; ++k) worst = std::max(worst, std::abs(energy_total(s, k) - b.initial_total));
  b.closure = worst / std::abs(b.reference);
  return b;
}

}  // namespace talus
