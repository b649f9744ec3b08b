// The one skeleton of running a campaign's runs on this machine, shared by `talus run` (study/cli/run.cpp)
// and an array task of `talus submit` (`talus run --task I --tasks M`, study/cluster/submission.cpp): load the campaign
// with the command's overrides, check and lock the store, choose the runs, run them through the queue
// with progress, and say what is left. Each command gives the steps it does its own way (RunnerSteps);
// run_campaign calls them in this order.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "study/campaign/campaign_file.hpp"
#include "study/common/ending.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/store_paths.hpp"
#include "study/queue/progress.hpp"
#include "study/queue/queue.hpp"

namespace talus {

// `talus run`'s options (an array task's too: --task, --tasks, --task-runs).
struct RunOptions {
  std::string campaign, store;
  bool store_given = false;  // --store was given (perhaps as '', which is refused, not ignored)
  int jobs = 0, threads = 0;
  bool retry_failed = false;
  double checkpoint_minutes = -1;
  int task = -1, tasks = 0;  // an array task of talus submit (study/cluster/submission.hpp)
  std::string task_runs;
  bool is_task() const { return tasks > 0 || task >= 0; }
};

// What the skeleton resolved before the first step: the campaign with the overrides, its store's
// files, threads per run and runs at once.
struct Runner {
  CampaignSpec campaign;
  StorePaths paths;
  int threads = 1, jobs = 1;
};

// The runs a runner runs, in queue order, and how the progress line counts them.
struct Batch {
  std::vector<RunSpec> runs;
  int total = 0;   // runs the progress line counts
  int before = 0;  // of which were finished (or are run elsewhere) before this command
};

class RunnerSteps {
 public:
  virtual ~RunnerSteps() = default;
  // Checks of the options alone, before the campaign is read: Ending::ok to go on, else how it ends.
  virtual Ending check_options() { return Ending::ok; }
  // Runs at once, given the campaign (with --jobs in place) and threads per run.
  virtual int jobs(const CampaignSpec& c, int threads) const = 0;
  // Checks the store and takes its lock: Ending::ok to go on, else how it ends (nothing written).
  virtual Ending open(const Runner& s) = 0;
  // The runs to run, with the header that says what the runner does: Ending::ok, else how it ends.
  virtual Ending choose_runs(const Runner& s, Batch* batch) = 0;
  // A line for the user (and the campaign's log, if the command keeps one).
  virtual void say(const std::string& line) = 0;
  virtual Logger* log() { return nullptr; }
  // Called after each finished run (an empty function: nothing to do).
  virtual std::function<void(const RunRecord&)> after_each_run() { return {}; }
  // After the queue: says what is left; how the command ends.
  virtual Ending close(const Runner& s, const Batch& batch, const QueueReport& rep) = 0;
};

// The skeleton; its own warnings and refusals go to `io`, the progress to `status`.
Ending run_campaign(const RunOptions& o, RunnerSteps& steps, const Console& io, StatusOutput& status);

// How a runner ends with `failed` runs failed and `pending` not finished.
Ending runner_ending(bool stopped, int failed, int pending);

}  // namespace talus
