#include "bench.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace talus {

namespace {
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 2) return 0;
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= double(n), mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
}

}  // namespace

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
  const Timers before = sim.stepper().timers();
  const std::size_t rebuilds_before = sim.pairs().rebuilds();
  sim.stepper().keep_step_work(true);
  r.first_step = sim.steps();
  const double t0 = omp_get_wtime();
  sim.step(steps);
  r.seconds = omp_get_wtime() - t0;
  const Timers& after = sim.stepper().timers();
  r.split.neighbour = after.neighbour - before.neighbour;
  r.split.force = after.force - before.force;
  r.split.integrate = after.integrate - before.integrate;
  r.split.other = r.seconds - r.split.neighbour - r.split.force - r.split.integrate;
  r.split.thread.resize(after.thread.size());
  for (std::size_t t = 0; t < after.thread.size(); ++t) r.split.thread[t] = after.thread[t] - before.thread[t];
  r.rebuilds = sim.pairs().rebuilds() - rebuilds_before;
  const std::vector<std::vector<float>>& work = after.step_work;
  std::size_t kept = steps;
  for (const auto& w : work) kept = std::min(kept, w.size());
  for (const auto& w : work) {
    std::vector<float> sorted(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(kept));
    std::sort(sorted.begin(), sorted.end());
    r.work_median_us.push_back(kept ? sorted[kept / 2] : 0.0);
    r.work_p90_us.push_back(kept ? sorted[std::min(kept - 1, kept * 9 / 10)] : 0.0);
  }
  if (work.size() > 1 && kept > 0) {
    double excess = 0;
    for (std::size_t s = 0; s < kept; ++s) {
      double most = 0, sum = 0;
      for (const auto& w : work) most = std::max(most, double(w[s])), sum += w[s];
      excess += most - sum / double(work.size());
    }
    r.barrier_excess_us = excess / double(kept);
    std::vector<double> w0(work[0].begin(), work[0].begin() + static_cast<std::ptrdiff_t>(kept));
    std::vector<double> w1(work[1].begin(), work[1].begin() + static_cast<std::ptrdiff_t>(kept));
    r.work_correlation = correlation(w0, w1);
    std::vector<double> d(kept);
    for (std::size_t s = 0; s < kept; ++s) d[s] = w0[s] - w1[s];
    r.difference_lag1 = correlation(std::vector<double>(d.begin(), d.end() - 1), std::vector<double>(d.begin() + 1, d.end()));
  }
  for (const auto& w : work) r.step_work_us.emplace_back(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(kept));
  for (const auto& w : after.step_wait)  // pushed with the work: as long
    r.step_wait_us.emplace_back(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(kept));
  for (int t = 0; t < sim.stepper().balance().threads(); ++t) r.shares.push_back(sim.stepper().balance().share(t));
  r.particle_steps_per_s = double(params.particles) * double(steps) / r.seconds;
  return r;
}

}  // namespace talus
