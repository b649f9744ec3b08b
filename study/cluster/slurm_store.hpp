// The SLURM side of a store (docs/cluster.md): <store>.d/slurm/ (the job scripts, the run lists, the
// logs and jobs.txt, the jobs submitted), <store>.d/locks/ (one lock a run, held by the array task
// running it), and what squeue says of the jobs.
#pragma once
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "study/common/ending.hpp"
#include "study/store/run_status.hpp"
#include "study/store/store_paths.hpp"

namespace talus {

std::string slurm_dir(const StorePaths& p);
std::string locks_dir(const StorePaths& p);
std::string jobs_file(const StorePaths& p);

struct JobEntry {
  std::string id, kind;  // kind: "array" | "collate"
  int submission = 0;
};
// <store>.d/slurm/jobs.txt: "<job id> <array|collate> <submission> <tasks|-> <UTC>" a line.
std::vector<JobEntry> read_jobs(const StorePaths& p);
void append_job(const StorePaths& p, const std::string& id, const std::string& kind, int submission,
                const std::string& tasks);

// squeue's states of one job's tasks ("RUNNING", "PENDING", ...); nullopt when squeue failed for
// another reason than the job having left the queue.
std::optional<std::vector<std::string>> squeue_states(const std::string& squeue, const std::string& job,
                                                      std::string* why);

// The run files of the store: run id -> status (unreadable files are not finished runs).
std::map<std::string, RunStatus> finished_runs(const StorePaths& paths);
// The run has a run file (with `retry_failed`, one that did not fail).
bool is_finished(const StorePaths& paths, const std::string& id, bool retry_failed);

// The per-run lock file of a run (held by the task running it).
std::string run_lock_path(const StorePaths& paths, const std::string& run_id);
// Runs of `ids` whose per-run lock is held right now (running in an array task somewhere).
std::set<std::string> runs_running_in_tasks(const StorePaths& paths, const std::vector<std::string>& ids);
// For `talus status`: the SLURM jobs of the store (<store>.d/slurm/jobs.txt) that squeue still
// lists, with their states, on io.out. Says nothing when there is no jobs.txt or no squeue.
void print_slurm_status(const StorePaths& paths, const Console& io);

}  // namespace talus
