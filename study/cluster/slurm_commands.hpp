// The SLURM commands (sbatch, squeue, scancel, scontrol, sinfo) as child processes, with a time limit on
// each, and the paths the job scripts name.
#pragma once
#include <string>
#include <vector>

namespace talus {

// The executable `name` on PATH, or "".
std::string find_in_path(const std::string& name);

struct CommandResult {
  int status = -1;  // exit code; -1 when it could not run or was killed
  bool timed_out = false;  // killed after client_timeout_s() without an answer
  std::string out, err;
};
// Runs argv (no shell) and collects its stdout and stderr; a command that does not answer within
// TALUS_SLURM_TIMEOUT seconds is killed.
CommandResult run_command(const std::vector<std::string>& argv);

std::string first_line(const std::string& s);   // the first line of `s`, trimmed
std::string absolute_path(const std::string& p);
std::string self_executable();                  // this talus binary (/proc/self/exe), else "talus"

}  // namespace talus
