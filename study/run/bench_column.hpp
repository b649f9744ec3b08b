// `talus bench`'s column: the settled column of the bench's parameters from the settled-column cache
// (study/run/settled_column.hpp: <cache_dir>/<settle_id>.bin), or settled here and cached; then released and
// timed by engine/bench.hpp.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "engine/bench.hpp"

namespace talus {

// `cache_dir` "" for no cache. `settle_control` ticks while the column settles (the command's progress);
// `settled` is called once the column is ready, before anything is timed.
BenchResult run_bench(const Params& params, uint64_t steps, int threads, const std::string& cache_dir,
                      const RunControl& settle_control = {}, const std::function<void()>& settled = {});

}  // namespace talus
