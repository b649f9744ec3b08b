// One run, from its RunSpec to its RunRecord: the glue between engine and analysis.
//   - a checkpoint <store>.d/checkpoints/<run_id>.ckpt (Simulation::save + CollapseRecorder::save,
//     written atomically every checkpoint_minutes and when asked to stop) is resumed from;
//   - else the settled column <store>.d/settled/<settle_id>.bin is reused (study/run/settled_column.hpp;
//     Simulation::adopt_params: every Bo of a column shares one settling); two jobs never settle the
//     same column at once (a mutex per settle_id);
//   - else the column is built and settled, and cached.
// A run that ends (at rest, stable, or failed) is written to <store>.d/runs/<run_id>.h5 and its
// checkpoint removed. Every run goes through the same save/load of the settled column, so a run
// that settled its own column and one that found it cached step through identical bits.
#pragma once
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "study/run/job_progress.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/store/state_file.hpp"
#include "study/store/store.hpp"

namespace talus {

// One mutex per settled column.
class SettleLocks {
 public:
  std::mutex& of(const std::string& settle_id);
 private:
  std::mutex m_;
  std::map<std::string, std::unique_ptr<std::mutex>> locks_;
};

struct JobContext {
  const StorePaths* paths = nullptr;        // null: no cache, no run file (talus simulate writes its own)
  std::string checkpoint_file;              // without a store: where to checkpoint ("" for nowhere)
  double checkpoint_minutes = 3.0;
  int threads = 1;                          // OpenMP threads of the run
  // When set: the threads the run may use now, asked at every tick (the queue's CoreShare: a run takes
  // the cores of finished workers once no run is left to start); the run changes to it between two runs
  // of steps, which changes no bit of its results.
  std::function<int()> threads_now;
  const std::atomic<bool>* stop = nullptr;  // when set: checkpoint and return Interrupted
  const std::atomic<bool>* halt = nullptr;  // the same, set by the queue (a full disk)
  bool should_stop() const { return (stop && stop->load()) || (halt && halt->load()); }
  SettleLocks* settle_locks = nullptr;
  std::function<void(const JobProgress&)> on_progress;
  std::function<void(const std::string&)> on_event;  // "resumed from checkpoint at ..." etc.
};

// The context of one runner of a campaign's runs (talus run, or one SLURM array task): the store's
// files, the checkpoint interval, threads per run, the stop flag and the shared settle locks.
inline JobContext campaign_context(const StorePaths& paths, double checkpoint_minutes, int threads,
                                   const std::atomic<bool>* stop, SettleLocks& settle_locks) {
  JobContext ctx;
  ctx.paths = &paths;
  ctx.checkpoint_minutes = checkpoint_minutes;
  ctx.threads = threads;
  ctx.stop = stop;
  ctx.settle_locks = &settle_locks;
  return ctx;
}

enum class JobEnd { Finished, Interrupted };

struct JobOutcome {
  JobEnd end = JobEnd::Finished;
  RunRecord record;   // when Finished (status done | stable | failed)
};

// Runs (or resumes) one run. Engine failures and exceptions become a failed record; a failure to
// write the run file throws, and so does NoSpace from any write (checkpoint, settled column, run
// file): a full disk is the environment's fault, so the run is left unrecorded, with its last
// good checkpoint, to run again once there is space. std::bad_alloc (memory ran out) is passed on
// the same way.
JobOutcome run_job(const RunSpec& spec, const JobContext& ctx);

// Steps between two ticks of a run of `particles` particles: a tick every ~0.3 s on this kind of machine.
uint64_t tick_steps_for(int64_t particles);

}  // namespace talus
