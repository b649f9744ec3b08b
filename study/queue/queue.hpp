// The job queue (docs/campaigns.md): J workers (std::thread) pull runs from one queue and run each with
// T OpenMP threads. A failed run is recorded and the others go on; a stop request (SIGINT/SIGTERM)
// makes every running job checkpoint and the workers take no new run.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "study/run/core_share.hpp"
#include "study/campaign/cost_model.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/store_paths.hpp"
#include "study/queue/progress.hpp"
#include "study/run/run_job.hpp"

namespace talus {

struct QueueReport {
  int done = 0, stable = 0, failed = 0, interrupted = 0;
  // The first write that found the disk full: the queue then stops as on a stop request (running
  // jobs checkpoint if they can, no new run starts) and the runs it touched stay pending.
  std::optional<NoSpace> no_space;
  // A run that ran out of memory (std::bad_alloc): the queue stops in the same way, the run stays
  // pending with its last checkpoint; what() of the first one.
  std::optional<std::string> no_memory;
};

// Default J: max(1, cores / T).
int default_jobs(int threads);

// The order in which to run `runs`: runs with a checkpoint first (they resume), then the campaign's order,
// except that the runs of one settled column are spread `spread` places apart, so that J workers
// (spread = J) rarely wait for one settling; a run is never moved ahead of its place. The default spread puts one run of every column before a
// second run of any (SLURM arrays, where many tasks start at once).
std::vector<RunSpec> schedule(std::vector<RunSpec> runs, const std::function<bool(const RunSpec&)>& has_checkpoint,
                              int64_t spread = INT64_MAX);

// The order in which `jobs` workers should take `runs` (talus run): longest expected first, by `model`
// (study/campaign/cost_model.hpp: N, a, Bo, the time step and the store's finished runs), so that the long runs do
// not end the campaign alone on one core. Runs with a checkpoint still go first (they resume). The order is
// that of a list schedule of the expected costs on `jobs` workers: each worker, when it is free, takes the
// longest run it can start at once (a run of a settled or cached column, or the first run of a column
// nobody settles: it settles it, and its cost counts the settling); only when every pending run's column
// is being settled by another worker does it take the run whose column is ready first. So the runs of one
// settled column never all wait on its settling: while one run settles it, the other workers take other
// columns. `settled(settle_id)` says that a column is cached already (null: none is).
std::vector<RunSpec> schedule_longest_first(std::vector<RunSpec> runs,
                                            const std::function<bool(const RunSpec&)>& has_checkpoint, int jobs,
                                            const CostModel& model,
                                            const std::function<bool(const std::string&)>& settled);

// The queue order of `talus run` for the runs `todo` on a store: longest first by the store's cost model
// (the finished run files teach it), or with `listed`, the campaign's order (schedule() with spread = jobs).
std::vector<RunSpec> queue_order(std::vector<RunSpec> todo, const StorePaths& paths, int jobs, bool listed);

// Runs every run of `runs` with `jobs` workers. `ctx` is copied per job (its on_progress is set
// per worker slot to feed `progress`, its threads_now to the worker's share of the cores: CoreShare,
// with ctx.threads a run). `on_finished` is called (serialised) after each run file
// is written, e.g. to regenerate the store (a NoSpace it throws stops the queue too).
QueueReport run_queue(const std::vector<RunSpec>& runs, int jobs, const JobContext& ctx, Progress& progress,
                      const std::function<void(const RunRecord&)>& on_finished);

}  // namespace talus
