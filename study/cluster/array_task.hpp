// An array task of `talus submit` (docs/cluster.md): `talus run CAMPAIGN --task I --tasks M [--task-runs
// FILE]` runs the runs of index i = I (mod M) of FILE (one run id a line, as talus submit writes it), or of
// the campaign's runs in queue order, with the same run code as `talus run` (queue/campaign_runner.hpp), so
// results are bitwise those of a local run. It writes each finished run atomically to <store>.d/runs/,
// checkpoints, and never regenerates the store. Tasks hold the store's lock shared (a `talus run` or `talus
// collate` waits for them) and each run's own lock, <store>.d/locks/<run_id>.lock, exclusively: two tasks (of
// one array, or of two submissions) never run the same run.
#pragma once
#include "study/common/ending.hpp"
#include "study/queue/campaign_runner.hpp"

namespace talus {

// Its lines go to `io`, its progress to `status`.
Ending run_array_task(const RunOptions& o, const Console& io, StatusOutput& status);

}  // namespace talus
