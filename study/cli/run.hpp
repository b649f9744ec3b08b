// `talus run CAMPAIGN`: runs or resumes a campaign on this machine, under the store's lock, and keeps
// the store regenerated from its run files as runs finish. With --task/--tasks it is an array task of
// `talus submit` instead (study/cluster/submission.hpp). Both go through run_campaign (study/queue/campaign_runner.hpp).
#pragma once
#include "study/queue/campaign_runner.hpp"

namespace talus {

int cmd_run(const RunOptions& o);

// Why the store's files could not be written, or "": every folder and file of the store that exists
// must be writable (checked before any work: a read-only folder is bad input, exit 2).
std::string store_write_problem(const StorePaths& paths);

}  // namespace talus
