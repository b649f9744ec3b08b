// The `talus` command line (CLI11; README.md, docs/campaigns.md): the table of commands and their options;
// each command is its own file of cli/ (run.cpp, submit: cluster/submission.hpp, status.cpp, summary.cpp,
// collate.cpp, profile.cpp, simulate.cpp, bench.cpp, export.cpp). Exit codes: cli/exit_codes.hpp.
#pragma once

namespace talus {

int talus_main(int argc, char** argv);

}  // namespace talus
