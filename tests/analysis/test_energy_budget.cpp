// Closure of the energy budget on a synthetic series.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/energy_budget.hpp"

namespace talus {
namespace {

TimeSeries series_with(std::vector<double> potential, std::vector<double> kinetic, std::vector<double> dissipated) {
  TimeSeries s;
  const std::size_t n = potential.size();
  s.potential = potential;
  s.kinetic = kinetic;
  s.dissipated = dissipated;
  s.elastic.assign(n, 0.0);
  s.bond.assign(n, 0.0);
  s.broken.assign(n, 0.0);
  s.elastic[0] = 1.0;  // a settled column stores a little elastic energy...
  s.bond[0] = -1.0;    // ...and a little (negative: overlapping bonded pairs) bond energy
  return s;
}

TEST(EnergyBudget, ClosureIsTheWorstDriftOverTheInitialPotentialEnergy) {
  // E_p falls from 1000 J; kinetic and dissipated take it up; sample 2 is 3 J short, sample 3 2 J over.
  const TimeSeries s = series_with({1000, 900, 600, 300}, {0, 80, 200, 100}, {0, 20, 197, 602});
  const EnergyBudget b = energy_budget(s);
  EXPECT_DOUBLE_EQ(b.initial_total, 1000.0);  // 1000 + 0 + 1 - 1
  EXPECT_DOUBLE_EQ(b.reference, 1000.0);
  EXPECT_DOUBLE_EQ(b.closure, 0.003);
  EXPECT_DOUBLE_EQ(energy_total(s, 3), 1002.0);
}

TEST(EnergyBudget, UndefinedWithoutSamplesOrReference) {
  EXPECT_TRUE(std::isnan(energy_budget(TimeSeries{}).closure));
  EXPECT_TRUE(std::isnan(energy_budget(series_with({0, 0}, {0, 0}, {0, 0})).closure));
}

}  // namespace
}  // namespace talus
