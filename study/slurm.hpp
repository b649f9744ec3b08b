// A campaign as a SLURM job array (docs/cluster.md): `talus submit` resolves the campaign, freezes
// the list of runs not finished yet, writes <store>.d/slurm/array.sh and collate.sh (readable, with
// the exact `talus` command of each task) and calls sbatch --array, then a collate job with
// --dependency=afterany. Each array task is `talus run CAMPAIGN --task I --tasks M`: it runs its
// share of the frozen list with the same run code as `talus run` (run_campaign), so results
// are bitwise those of a local run; it writes each finished run atomically to <store>.d/runs/,
// checkpoints, and never regenerates the store. Tasks hold the store's lock shared (a `talus run`
// or `talus collate` waits for them) and each run's own lock, <store>.d/locks/<run_id>.lock,
// exclusively: two tasks (of one array, or of two submissions) never run the same run.
#pragma once
#include <set>
#include <string>
#include <vector>

#include "study/campaign_runner.hpp"
#include "study/fsutil.hpp"

namespace talus {

struct SubmitOptions {
  std::string campaign, store, partition, time;
  int cpus_per_task = 0;   // 0: the campaign's threads
  int threads = 0;         // threads per run (0: the campaign's threads:)
  int runs_per_task = 0;   // 0: cpus_per_task / threads (one round of runs per task)
  int max_parallel = 0;    // 0: no limit (%K left out)
  std::vector<std::string> setup;  // shell lines run before talus in each job (module load ...)
  std::string account, mem, qos, constraint;  // sbatch --account, --mem, --qos, --constraint ("": not given)
  std::vector<std::string> sbatch;            // more sbatch options, one "#SBATCH <line>" each (--gres=gpu:1)
  bool dry_run = false;
};
int cmd_submit(const SubmitOptions& o);

// `talus run CAMPAIGN --task I --tasks M [--task-runs FILE]`: runs the runs of index i ≡ I (mod M)
// of FILE (one run id a line, as written by talus submit), or of the campaign's runs in queue order.
int run_array_task(const RunOptions& o);

// The per-run lock file of a run (held by the task running it).
std::string run_lock_path(const StorePaths& paths, const std::string& run_id);
// Runs of `ids` whose per-run lock is held right now (running in an array task somewhere).
std::set<std::string> runs_running_in_tasks(const StorePaths& paths, const std::vector<std::string>& ids);
// For `talus status`: the SLURM jobs of the store (<store>.d/slurm/jobs.txt) that squeue still
// lists, with their states. Prints nothing when there is no jobs.txt or no squeue.
void print_slurm_status(const StorePaths& paths);

}  // namespace talus
