// `talus bench`: the standard scene (settled, bonded, released), timed over S steps of the
// dense collapse phase right after release (after one untimed step: the run's one-time setup).
#pragma once
#include <vector>
#include <cstdint>
#include <functional>
#include <string>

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
  bool settled_from_cache = false;
  double settle_seconds = 0;         // when not from the cache
};

// The settled column is cached in `cache_dir` (keyed by its settle signature) when not empty.
// `settle_control` ticks while the column settles (the command's progress); `settled` is called once the
// column is ready, before anything is timed.
BenchResult run_bench(const Params& params, uint64_t steps, int threads, const std::string& cache_dir,
                      const RunControl& settle_control = {}, const std::function<void()>& settled = {});

}  // namespace talus
