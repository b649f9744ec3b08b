#include "study/run/bench_column.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>

#include "study/common/atomic_file.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/run/settled_column.hpp"

namespace talus {

BenchResult run_bench(const Params& params, uint64_t steps, int threads, const std::string& cache_dir,
                      const RunControl& settle_control, const std::function<void()>& settled) {
  const std::string id = settle_id(params);
  const std::string cache = cache_dir.empty() ? std::string() : settled_column_path(cache_dir, id);
  std::optional<Simulation> column;
  if (!cache.empty()) column = read_settled_column(cache, id, threads, {});
  const bool from_cache = column.has_value();
  double settle_seconds = 0;
  if (!column) {
    const auto t0 = std::chrono::steady_clock::now();
    Simulation fresh(params, threads);
    fresh.build_column();
    if (fresh.settle(settle_control) != Outcome::AtRest)
      throw std::runtime_error("bench: settling failed: " + fresh.failure());
    settle_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!cache.empty()) make_dirs(cache_dir);
    column.emplace(keep_settled_column(fresh, cache, id, threads, {}));
  }
  column->adopt_params(params);
  if (settled) settled();
  BenchResult r = bench_released_column(*column, steps);
  r.settled_from_cache = from_cache;
  r.settle_seconds = settle_seconds;
  return r;
}

}  // namespace talus
