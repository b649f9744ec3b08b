// `talus status STORE`: done / stable / failed / running / pending runs of a store, who runs it, the SLURM
// jobs of a submission, and damaged files; or one run file's run. Exit 0 only when every run is finished
// and none failed.
#pragma once
#include <string>

namespace talus {

int cmd_status(const std::string& store);

}  // namespace talus
