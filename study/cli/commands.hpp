// The `talus` command line (CLI11; README.md, docs/campaigns.md): run, status, summary, collate,
// simulate, bench.
// Exit codes: 0 done, 1 a run failed, 2 bad input (nothing written), 130 stopped by SIGINT/SIGTERM.
#pragma once
#include <string>
#include <vector>

#include "study/campaign/run_parameters.hpp"

namespace talus {

int talus_main(int argc, char** argv);

// `--set key=value` for talus simulate: sets one engine or analysis parameter of `spec`.
// Returns "" or the message (naming the key, the valid range, and a suggestion for a misspelt key).
std::string apply_setting(RunSpec& spec, const std::string& setting);

}  // namespace talus
