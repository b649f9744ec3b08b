// `talus simulate`: one collapse with the paper's defaults and `--set key=value` changes, written to
// one run file (the layout of a store's run files, docs/store.md). Its --out is checked before any
// work; an existing file is kept unless --force; Ctrl-C keeps a checkpoint beside it, <out>.ckpt,
// that the same command resumes (the checkpoints of talus run: study/run/run_job.hpp).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "study/campaign/run_parameters.hpp"

namespace talus {

struct SimulateOptions {
  std::vector<std::string> sets;   // key=value
  std::string out = "run.h5";
  int threads = 0;                 // 0: recommended_threads(N)
  bool list = false;               // list the parameters instead
  bool force = false;              // overwrite an existing --out
  double checkpoint_minutes = 3.0;
};
int cmd_simulate(const SimulateOptions& o);

// The threads the README ("Threads") recommends for one run of N mobile grains: every core, but one
// below 500 grains, where a step is too short to share (two threads ran at 0.72x one at N = 400).
int recommended_threads(int64_t particles);

// Where talus simulate keeps the checkpoint of the run it writes to `out`.
std::string simulate_checkpoint_path(const std::string& out);
// <out>.lock: held by the `talus simulate` writing <out> for its whole run (removed at its end).
std::string simulate_lock_path(const std::string& out);

// `--set key=value` for talus simulate: sets one engine or analysis parameter of `spec`.
// Returns "" or the message (naming the key, the valid range, and a suggestion for a misspelt key).
std::string apply_setting(RunSpec& spec, const std::string& setting);

}  // namespace talus
