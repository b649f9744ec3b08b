#include "study/cli/bench.hpp"

#include <cstdio>

#include "engine/load_balance.hpp"
#include "study/campaign/cost_model.hpp"
#include "study/cli/exit_codes.hpp"
#include "study/cli/terminal.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/output_path.hpp"
#include "study/common/wait_policy.hpp"
#include "study/queue/progress.hpp"
#include "study/run/bench_column.hpp"
#include "study/run/run_job.hpp"

namespace talus {

using namespace cli;

// The per-step log of `talus bench --trace FILE` (read by bench/wait_windows.py): a CSV of each thread's
// work and wait in each timed step, the step numbered as the balancer counts its windows.
namespace {

std::string bench_trace(const BenchResult& b) {
  std::string out = "# talus bench --trace: N = " + std::to_string(b.particles) + ", " + std::to_string(b.threads) +
                    " thread(s), " + std::to_string(b.steps) + " steps; window " +
                    std::to_string(LoadBalance::kWindow) + " steps\nstep,thread,work_us,wait_us\n";
  char line[128];
  for (std::size_t t = 0; t < b.step_work_us.size(); ++t)
    for (std::size_t s = 0; s < b.step_work_us[t].size(); ++s) {  // (the two logs are pushed together)
      std::snprintf(line, sizeof line, "%llu,%zu,%.2f,%.2f\n", (unsigned long long)(b.first_step + s), t,
                    double(b.step_work_us[t][s]), double(b.step_wait_us[t][s]));
      out += line;
    }
  return out;
}

// run_bench, with the settling's progress shown as talus run shows it (a first bench settles for minutes
// at N = 10 000); the status line is gone before the timed steps start.
BenchResult bench_with_settle_progress(const Params& p, uint64_t steps, int threads, const std::string& cache) {
  RunSpec spec;
  spec.engine = p;
  assign_id(spec);
  StreamStatus status(stdout);
  std::optional<Progress> progress;
  progress.emplace(1, 0, 1, nullptr, &status);
  PlannedRun settle{spec.id, p.particles, {CostModel().expected(p).settle, 0.0}, 0.0};
  settle.settle_alone = settle.cost.settle;
  progress->plan({settle});
  RunControl control;
  control.tick_steps = tick_steps_for(p.particles);
  control.on_tick = [&](const Simulation& s) {
    JobProgress jp;
    jp.run_id = spec.id;
    jp.label = "bench column";
    jp.phase = "settling";
    jp.time = s.time();
    jp.steps = s.steps();
    jp.particles = static_cast<int64_t>(s.particles().size());
    progress->update(0, jp);
    return true;
  };
  return run_bench(p, steps, threads, cache, control, [&] { progress.reset(); });
}

}  // namespace

int cmd_bench(int64_t particles, uint64_t steps, int threads, double bo, const std::string& cache,
              const std::string& trace) {
  Params p;
  p.particles = particles;
  p.bo = bo;
  if (std::string why = p.check(); !why.empty()) {
    error("bench: " + why);
    return kExitInput;
  }
  if (!trace.empty()) {  // checked before the run: a bad path costs nothing and writes nothing
    if (std::string why = check_output_file(trace, "trace.csv"); !why.empty()) {
      error("bench --trace " + trace + ": " + why);
      return kExitInput;
    }
  }
  if (!cache.empty()) make_dirs(cache);
  BenchResult b = bench_with_settle_progress(p, steps, threads, cache);
  std::printf("talus bench: N = %lld mobile particles, Bo = %g, %llu steps, %d thread(s)%s\n",
              (long long)b.particles, bo, (unsigned long long)b.steps, b.threads,
              b.settled_from_cache ? " (settled column from the cache)" : "");
  if (b.threads > 1) std::printf("  %s\n", wait_policy_text().c_str());
  if (!b.settled_from_cache) std::printf("  settling: %.2f s\n", b.settle_seconds);
  std::printf("  %.4g particle-steps/s (%.3f s), %.2f pairs/particle, %zu neighbour rebuilds\n",
              b.particle_steps_per_s, b.seconds, b.pairs_per_particle, b.rebuilds);
  double tot = b.split.neighbour + b.split.force + b.split.integrate + b.split.other;
  if (tot > 0)
    std::printf("  split: neighbour %.1f%%, force %.1f%%, integrate %.1f%%, other %.1f%%\n",
                100 * b.split.neighbour / tot, 100 * b.split.force / tot, 100 * b.split.integrate / tot,
                100 * b.split.other / tot);
  // where each thread's time went (the two-thread analysis of docs/performance.md)
  for (std::size_t t = 0; t < b.split.thread.size(); ++t) {
    const PhaseTimes& ph = b.split.thread[t];
    const double other = b.seconds - ph.total();
    std::printf("  thread %zu: kick %.3f s, pack %.3f s, pairs %.3f s, wait %.3f s, gather %.3f s, rebuild %.3f s, "
                "split %.3f s, other %.3f s\n",
                t, ph.kick, ph.pack, ph.pairs, ph.wait, ph.gather, ph.rebuild, ph.split, other);
  }
  if (!b.work_median_us.empty()) {
    std::printf("  work a step:");
    for (std::size_t t = 0; t < b.work_median_us.size(); ++t)
      std::printf("%s thread %zu median %.1f us, 90th percentile %.1f us", t ? ";" : "", t, b.work_median_us[t],
                  b.work_p90_us[t]);
    std::printf("\n");
  }
  if (b.work_median_us.size() > 1)  // what the step's barrier costs from the threads' step-to-step scatter
    std::printf("  slowest thread over the mean, a step: %.1f us (correlation of threads 0 and 1's work %.2f; of their "
                "difference with the next step's %.2f)\n",
                b.barrier_excess_us, b.work_correlation, b.difference_lag1);
  if (b.shares.size() > 1) {  // the threads' shares of the loops, balanced to their measured speeds
    std::printf("  thread shares:");
    for (double sh : b.shares) std::printf(" %.3f", sh);
    std::printf("\n");
  }
  if (!trace.empty()) {
    write_file_atomic(trace, bench_trace(b));
    std::printf("  per-step log: %s (bench/wait_windows.py %s)\n", trace.c_str(), trace.c_str());
  }
  return kExitOk;
}

}  // namespace talus
