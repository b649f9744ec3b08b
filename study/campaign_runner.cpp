#include "study/campaign_runner.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "study/cli_common.hpp"
#include "study/cost_model.hpp"
#include "study/run_job.hpp"
#include "study/run_limits.hpp"
#include "study/signals.hpp"

namespace talus {

namespace {

using namespace cli;  // exit codes, error(), load_campaign_or_report()

// The campaign with the command's --store, --threads, --jobs and --checkpoint-minutes in place;
// nothing after printing why.
std::optional<CampaignSpec> campaign_with_overrides(const RunOptions& o) {
  auto c = load_campaign_or_report(o.campaign);
  if (!c) return std::nullopt;
  if (o.store_given) {  // the checks of `store:` (its folder must exist: only results/ is made)
    if (std::string why = check_store_path(o.store); !why.empty()) {
      error("--store " + o.store + ": " + why);
      return std::nullopt;
    }
    c->store = o.store;
  }
  if (o.threads > 0) c->threads = o.threads;
  if (o.jobs > 0) c->jobs = o.jobs;
  if (o.checkpoint_minutes >= 0) c->checkpoint_minutes = o.checkpoint_minutes;
  return c;
}

// The batch through the queue, with the plan's costs on the progress line.
QueueReport run_batch(const Runner& s, const Batch& batch, RunnerSteps& steps) {
  const auto plan = plan_of_store(batch.runs, s.paths);
  steps.say(plan.second);
  flush_stdout();
  SettleLocks settle_locks;
  const JobContext ctx =
      campaign_context(s.paths, s.campaign.checkpoint_minutes, s.threads, &stop_requested(), settle_locks);
  Progress progress(batch.total, batch.before, s.jobs, steps.log(), Progress::stdout_is_tty());
  progress.plan(plan.first);
  return run_queue(batch.runs, s.jobs, ctx, progress, steps.after_each_run());
}

}  // namespace

int run_campaign(const RunOptions& o, RunnerSteps& steps) {
  if (int rc = steps.check_options(); rc != kExitOk) return rc;
  auto c = campaign_with_overrides(o);
  if (!c) return kExitInput;
  Runner s;
  s.campaign = std::move(*c);
  s.threads = std::max(1, s.campaign.threads);
  if (const int cores = machine_cores(); s.threads > cores) {  // more would only wait on each other
    error("warning: " + std::to_string(s.threads) + " threads a run is more than the " + std::to_string(cores) +
          " core(s) of this machine; each run takes " + std::to_string(cores));
    s.threads = cores;
  }
  s.jobs = steps.jobs(s.campaign, s.threads);
  s.paths = StorePaths::of(s.campaign.store);
  std::vector<RunSpec> to_run;  // (a finished run needs no memory: those without a run file)
  for (const auto& r : s.campaign.runs)
    if (!file_exists(s.paths.run_file(r.id))) to_run.push_back(r);
  if (std::string why = memory_problem(to_run, s.jobs, available_memory()); !why.empty())
    return refuse(s.campaign.file + ": " + why);
  if (int rc = steps.open(s); rc != kExitOk) return rc;
  install_stop_handlers();
  Batch batch;
  if (int rc = steps.choose_runs(s, &batch); rc != kExitOk) return rc;
  const QueueReport rep = run_batch(s, batch, steps);
  return steps.close(s, batch, rep);
}

int runner_exit_code(bool stopped, int failed, int pending) {
  if (stopped) return kExitStopped;
  return (failed > 0 || pending > 0) ? kExitFailed : kExitOk;
}

}  // namespace talus
