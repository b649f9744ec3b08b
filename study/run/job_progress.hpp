// What a running job says of itself at each tick (queue/progress.hpp draws it).
#pragma once
#include <cstdint>
#include <string>

namespace talus {

// What a job reports at each tick.
struct JobProgress {
  std::string run_id;
  std::string label;        // what the run varies ("a=1 bo=30"), may be ""
  std::string phase;        // "settling" | "collapse"
  double time = 0;          // simulated time in the phase [s]
  double tau_ff = 0;        // free-fall time of the column [s] (0 while unknown)
  uint64_t steps = 0;       // steps of the phase
  int64_t particles = 0;    // particles stepped (walls and floor included)
};

}  // namespace talus
