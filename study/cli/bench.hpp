// `talus bench`: particle-steps per second of the collapse kernel on a settled column (run/bench_column.hpp),
// with each thread's split of its time, and with --trace a per-step log.
#pragma once
#include <cstdint>
#include <string>

namespace talus {

int cmd_bench(int64_t particles, uint64_t steps, int threads, double bo, const std::string& cache,
              const std::string& trace);

}  // namespace talus
