#include "bench.hpp"

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <utility>

namespace talus {

BenchResult bench_released_column(Simulation& sim, uint64_t steps) {
  const Params params = sim.params();
  BenchResult r;
  r.particles = params.particles;
  r.steps = steps;
  r.threads = sim.threads();
  sim.release();
  r.pairs_per_particle = double(sim.pairs().size()) / double(params.particles);
  // One step untimed: a run's one-time costs (the threads' start, the first touch of the step's
  // buffers: ~4 ms at N = 10 000 on two threads, docs/performance.md "Benchmarking") are not a step's.
  // LAMMPS's "Loop time", which bench/lammps_side_by_side.sh compares with, leaves its setup out too.
  sim.step(1);
  const std::size_t rebuilds_before = sim.pairs().rebuilds();
  StepProfile profile(/*keep_log=*/true);
  sim.stepper().set_profile(&profile);
  r.first_step = sim.steps();
  const double t0 = omp_get_wtime();
  sim.step(steps);
  r.seconds = omp_get_wtime() - t0;
  sim.stepper().set_profile(nullptr);
  r.split.neighbour = profile.neighbour;
  r.split.force = profile.force;
  r.split.integrate = profile.integrate;
  r.split.other = r.seconds - r.split.neighbour - r.split.force - r.split.integrate;
  r.split.thread = profile.thread;
  r.rebuilds = sim.pairs().rebuilds() - rebuilds_before;
  StepWorkStats stats = step_work_stats(profile);
  r.work_median_us = std::move(stats.median_us), r.work_p90_us = std::move(stats.p90_us);
  r.barrier_excess_us = stats.barrier_excess_us;
  r.work_correlation = stats.work_correlation, r.difference_lag1 = stats.difference_lag1;
  const auto kept = static_cast<std::ptrdiff_t>(profile.logged_steps());
  for (const auto& w : profile.step_work) r.step_work_us.emplace_back(w.begin(), w.begin() + kept);
  for (const auto& w : profile.step_wait) r.step_wait_us.emplace_back(w.begin(), w.begin() + kept);
  for (int t = 0; t < sim.stepper().balance().threads(); ++t) r.shares.push_back(sim.stepper().balance().share(t));
  r.particle_steps_per_s = double(params.particles) * double(steps) / r.seconds;
  return r;
}

}  // namespace talus
