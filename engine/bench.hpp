// `talus bench`: the standard scene (settled, bonded, released), timed over S steps of the
// dense collapse phase right after release (after one untimed step: the run's one-time setup).
// The settled column comes from the caller (study/bench_column.hpp takes it from the settled-column
// cache or settles it).
#pragma once
#include <vector>
#include <cstdint>

#include "simulation.hpp"

namespace talus {

struct BenchResult {
  int64_t particles = 0;
  uint64_t steps = 0;
  int threads = 1;
  double seconds = 0;                // wall time of the timed steps
  double particle_steps_per_s = 0;   // mobile particles * steps / seconds
  double pairs_per_particle = 0;     // listed pairs per mobile particle at the start
  Timers split;                      // of the timed steps
  std::size_t rebuilds = 0;          // during the timed steps
  std::vector<double> shares;        // each thread's share of the loops at the end (LoadBalance)
  // Per step, each thread's work [µs]: its median and 90th percentile, and (two threads or more) the
  // mean over the steps of the slowest thread's work minus the threads' mean: the wait that the step's
  // barrier costs on average, from the step-to-step scatter of the threads' speeds.
  std::vector<double> work_median_us, work_p90_us;
  double barrier_excess_us = 0;
  // Whether that scatter is shared or the threads' own: the correlation of threads 0 and 1's work over the
  // steps, and of their difference from one step to the next (both near 0: independent, step by step).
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
