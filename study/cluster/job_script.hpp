// The two job scripts of a submission (docs/cluster.md): <store>.d/slurm/array.sh, whose task I runs
// `talus run CAMPAIGN --task I --tasks M`, and collate.sh, which rebuilds the store after the array; both
// readable, with Talus's #SBATCH lines, then the site's, and every outside text quoted for the shell.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "study/campaign/campaign_file.hpp"
#include "study/store/store_paths.hpp"

namespace talus {

// `talus submit`'s options.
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

// How each array task runs its share: threads per run, CPUs of the task, runs at once, runs in all.
struct TaskShape {
  int threads = 1, cpus = 1, jobs = 1, per_task = 1;
};

// One submission: its number, its files in <store>.d/slurm/, and what its scripts say.
struct Submission {
  int number = 1;
  int runs = 0, tasks = 0;
  std::string store, sdir;  // the store (absolute) and its SLURM folder
  std::string campaign_copy, runs_file, array_sh, collate_sh;
  std::string array_arg;     // --array=0-(tasks-1)[%K]
  std::string command_line;  // the `talus submit` command the scripts quote
  std::string talus, cwd;    // the binary the jobs run, and where they start
};

// "" or the message for a site option (--account, --mem, --qos, --constraint, --sbatch) that would break
// the job script or that sbatch would refuse.
std::string check_site_options(const SubmitOptions& o);
// "" or why a text that reaches the job scripts as is cannot (the --setup lines, the store's path).
std::string check_script_text(const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths);

// The `talus submit` command line the scripts quote: running it again runs what is left.
std::string submit_command_line(const SubmitOptions& o, const CampaignSpec& c);

std::string array_script(const Submission& s, const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths,
                         const TaskShape& shape, std::size_t campaign_runs);
std::string collate_script(const Submission& s, const SubmitOptions& o, const CampaignSpec& c,
                           const StorePaths& paths);

}  // namespace talus
