// The bounds a run must keep before it starts (docs/campaigns.md, "Limits"): the size of a file read
// whole, the expected cost of a run, its memory against the machine's, and its threads against the cores.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "study/campaign/run_parameters.hpp"

namespace talus {

// A campaign file or a task list is read whole: at most this many bytes (100 000 runs written out one a
// line fit in a tenth of it).
inline constexpr std::uintmax_t kMaxInputBytes = 64ull << 20;

// The text of a file read whole, or nothing with *why: it is not a regular file (a FIFO, a device such
// as /dev/zero, a folder), cannot be opened, or holds more than max_bytes (read at most max_bytes + 1).
std::optional<std::string> read_input_file(const std::string& path, std::uintmax_t max_bytes, std::string* why);

// The largest expected cost of one run, in particle-steps (mobile grains x steps): about 1 600 times the
// paper's largest run (N = 10 000, a = 16.1: 6.2e10 expected), months of one core at 1e7 particle-steps/s. Past it (or when the cost is not finite) a run is refused.
inline constexpr double kMaxRunParticleSteps = 1e14;
// The time step must stay a small part of the column's free-fall time, or grains fall through their
// contacts within a few steps: at least this many steps per free-fall time.
inline constexpr double kMinStepsPerFreeFall = 100;

// "" or why the run cannot be run in a bounded time, with its expected cost and the parameters that set
// it (the prior of study/campaign/cost_model.hpp: the same figures as the ETA's). Machine-independent.
std::string cost_problem(const Params& p);

// What a run is expected to hold in memory, in bytes: its state (grains, pair list, buffers) and the
// snapshots it keeps (snapshot_every_tff or snapshots, analysis/capture.hpp) with their copies when a
// checkpoint and the run file are written.
struct MemoryEstimate {
  double state = 0, snapshots = 0;
  double snapshot_count = 0;
  double total() const { return state + snapshots; }
};
MemoryEstimate estimate_memory(const RunSpec& r);

// The memory this process may still take, in bytes: MemAvailable (/proc/meminfo), and no more than
// the address-space limit (ulimit -v) allows; 0 when unknown.
double available_memory();

// "" or why `runs`, `jobs` of them at once, cannot fit in `available` bytes (0: unknown, nothing is
// refused): the figure, and the parameter to change.
std::string memory_problem(const std::vector<RunSpec>& runs, int jobs, double available);

// "12 MB", "3.4 GB" (powers of 1000).
std::string format_bytes(double bytes);

// The machine's cores (this process's CPU affinity), at least 1.
int machine_cores();

}  // namespace talus
