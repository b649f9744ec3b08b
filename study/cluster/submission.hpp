// `talus submit` (docs/cluster.md): resolves the campaign, freezes the list of runs not finished yet, writes
// <store>.d/slurm/array.sh and collate.sh (cluster/job_script.hpp) and calls sbatch --array, then a collate
// job with --dependency=afterany. Each array task is cluster/array_task.hpp.
#pragma once
#include "study/cluster/job_script.hpp"
#include "study/common/ending.hpp"

namespace talus {

Ending submit(const SubmitOptions& o, const Console& io);

}  // namespace talus
