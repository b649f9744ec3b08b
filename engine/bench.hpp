// `talus bench`: the standard scene (settled, bonded, released), timed over S steps of the
// dense collapse phase right after release (after one untimed step: the run's one-time setup).
// The settled column comes from the caller (study/run/bench_column.hpp takes it from the settled-column
// cache or settles it).
#pragma once
#include <vector>
#include <cstdint>

#include "simulation.hpp"

namespace talus {

// Where the timed steps' time went [s] (from the stepper's StepProfile): the neighbour rebuilds, the
// force work, the first half kicks, the rest; and each thread's phases.
struct BenchSplit {
  double neighbour = 0, force = 0, integrate = 0, other = 0;
  std::vector<PhaseTimes> thread;
};

struct BenchResult {
  int64_t particles = 0;
  uint64_t steps = 0;
  int threads = 1;
  double seconds = 0;                // wall time of the timed steps
  double particle_steps_per_s = 0;   // mobile particles * steps / seconds
  double pairs_per_particle = 0;     // listed pairs per mobile particle at the start
  BenchSplit split;                  // of the timed steps
  std::size_t rebuilds = 0;          // during the timed steps
  std::vector<double> shares;        // each thread's share of the loops at the end (LoadBalance)
  // The per-step work statistics of the timed steps (StepWorkStats, engine/step_profile.hpp).
  std::vector<double> work_median_us, work_p90_us;
  double barrier_excess_us = 0;
  double work_correlation = 0, difference_lag1 = 0;
  // The per-step log itself (`talus bench --trace`): each thread's work and wait in each timed step [µs],
  // the first of them the simulation's step first_step (the balancer's windows are counted from step 0).
  std::vector<std::vector<float>> step_work_us, step_wait_us;
  uint64_t first_step = 0;
  bool settled_from_cache = false;   // (set by the caller that found the column)
  double settle_seconds = 0;         // when not from the cache
};

// Releases `column` (a Simulation in phase Settled, with the bench's parameters) and times `steps` steps
// of it on its threads.
BenchResult bench_released_column(Simulation& column, uint64_t steps);

}  // namespace talus
