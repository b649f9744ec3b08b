// The stability guard fires, with a message naming cause and fix, beyond the stable time step,
// and stays quiet at the default.
#include <gtest/gtest.h>

#include "engine/simulation.hpp"

using namespace talus;

namespace {
Params column(double dt_factor) {
  Params p;
  p.particles = 60;
  p.a = 1.0;
  p.dt_factor = dt_factor;
  p.quiet_tff = 1.0;
  return p;
}
}  // namespace

TEST(Guard, FiresBeyondTheStableTimeStep) {
  Simulation s(column(0.8), 1);
  const Outcome o = s.run({});
  EXPECT_EQ(o, Outcome::Unstable);
  EXPECT_NE(s.failure().find("dt_factor"), std::string::npos) << s.failure();
}

TEST(Guard, QuietAtTheDefaultTimeStep) {
  Simulation s(column(0.01), 1);
  const Outcome o = s.run({});
  EXPECT_TRUE(o == Outcome::AtRest || o == Outcome::Stable) << outcome_name(o) << ": " << s.failure();
  EXPECT_EQ(s.failure(), "");
  EXPECT_EQ(s.lost(), 0);
}

TEST(Guard, TooSoftContactsAreCalledOut) {
  Params p = column(0.01);
  p.kn = 1e5;  // overlaps of many R0 under the column's weight
  Simulation s(p, 1);
  const Outcome o = s.run({});
  EXPECT_EQ(o, Outcome::Unstable);
  EXPECT_NE(s.failure().find("kn"), std::string::npos) << s.failure();
}
