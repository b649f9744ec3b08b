// Hand-made scenes for the engine tests: a few particles placed by hand, stepped freely.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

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

// A checkpoint as an older engine wrote it: the sections from the last `tag` up to the end tag removed.
inline std::string without_sections_from(std::string bytes, const char* tag) {
  const std::size_t at = bytes.rfind(tag), end = bytes.rfind("ENDCKPT.");
  if (at == std::string::npos || end == std::string::npos || end < at) return bytes;
  return bytes.erase(at, end - at);
}

// Runs `s` to its end, pausing every `tick_steps` to save the whole state and load it again (with 1 and 2
// threads in turn when `alternate_threads`). Returns the outcome; `restores` counts the round trips.
inline Outcome run_through_checkpoints(Simulation& s, uint64_t tick_steps, bool alternate_threads, int& restores) {
  RunControl pause;
  pause.tick_steps = tick_steps;
  pause.on_tick = [](const Simulation&) { return false; };
  Outcome q = Outcome::Paused;
  restores = 0;
  while ((q = s.run(pause)) == Outcome::Paused) {
    std::stringstream ckpt;
    s.save(ckpt);
    s = Simulation::load(ckpt, alternate_threads ? 1 + restores % 2 : 1);
    ++restores;
  }
  return q;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Two runs in bitwise the same state: particles (state, ids, forces), springs and bonds, energy, steps.
inline void expect_same_state(const Simulation& a, const Simulation& b) {
  const Particles &p = a.particles(), &q = b.particles();
  EXPECT_TRUE(same_bits(p.x, q.x));
  EXPECT_TRUE(same_bits(p.z, q.z));
  EXPECT_TRUE(same_bits(p.vx, q.vx));
  EXPECT_TRUE(same_bits(p.vz, q.vz));
  EXPECT_TRUE(same_bits(p.omega, q.omega));
  EXPECT_TRUE(same_bits(p.theta, q.theta));
  EXPECT_TRUE(same_bits(p.id, q.id));
  EXPECT_TRUE(same_bits(p.fx, q.fx));
  EXPECT_TRUE(same_bits(p.torque, q.torque));
  EXPECT_TRUE(same_bits(a.pairs().spring(), b.pairs().spring()));
  EXPECT_TRUE(same_bits(a.pairs().bonded(), b.pairs().bonded()));
  EXPECT_EQ(a.bonds_intact(), b.bonds_intact());
  const Energy ea = a.energy(), eb = b.energy();
  EXPECT_EQ(std::memcmp(&ea, &eb, sizeof(Energy)), 0);
  EXPECT_EQ(a.steps(), b.steps());
}

}  // namespace talus::test
