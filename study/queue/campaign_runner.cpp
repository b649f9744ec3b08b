#include "study/queue/campaign_runner.hpp"
#include "study/queue/store_plan.hpp"

#include <algorithm>
#include <optional>

#include "study/campaign/cost_model.hpp"
#include "study/run/run_job.hpp"
#include "study/campaign/run_limits.hpp"
#include "study/queue/stop_signals.hpp"

namespace talus {

namespace {

// The campaign with the command's --store, --threads, --jobs and --checkpoint-minutes in place;
// nothing after printing why.
std::optional<CampaignSpec> campaign_with_overrides(const RunOptions& o, const Console& io) {
  auto c = load_campaign_or_report(o.campaign, io);
  if (!c) return std::nullopt;
  if (o.store_given) {  // the checks of `store:` (its folder must exist: only results/ is made)
    if (std::string why = check_store_path(o.store); !why.empty()) {
      say_error(io, "--store " + o.store + ": " + why);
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
QueueReport run_batch(const Runner& s, const Batch& batch, RunnerSteps& steps, StatusOutput& status) {
  const auto plan = plan_of_store(batch.runs, s.paths);
  steps.say(plan.second);
  status.flush();
  SettleLocks settle_locks;
  const JobContext ctx =
      campaign_context(s.paths, s.campaign.checkpoint_minutes, s.threads, &stop_requested(), settle_locks);
  Progress progress(batch.total, batch.before, s.jobs, steps.log(), &status);
  progress.plan(plan.first);
  return run_queue(batch.runs, s.jobs, ctx, progress, steps.after_each_run());
}

}  // namespace

Ending run_campaign(const RunOptions& o, RunnerSteps& steps, const Console& io, StatusOutput& status) {
  if (Ending e = steps.check_options(); e != Ending::ok) return e;
  auto c = campaign_with_overrides(o, io);
  if (!c) return Ending::bad_input;
  Runner s;
  s.campaign = std::move(*c);
  s.threads = std::max(1, s.campaign.threads);
  if (const int cores = machine_cores(); s.threads > cores) {  // more would only wait on each other
    say_error(io, "warning: " + std::to_string(s.threads) + " threads a run is more than the " + std::to_string(cores) +
          " core(s) of this machine; each run takes " + std::to_string(cores));
    s.threads = cores;
  }
  s.jobs = steps.jobs(s.campaign, s.threads);
  s.paths = StorePaths::of(s.campaign.store);
  std::vector<RunSpec> to_run;  // (a finished run needs no memory: those without a run file)
  for (const auto& r : s.campaign.runs)
    if (!file_exists(s.paths.run_file(r.id))) to_run.push_back(r);
  if (std::string why = memory_problem(to_run, s.jobs, available_memory()); !why.empty())
    return refuse(io, s.campaign.file + ": " + why);
  if (Ending e = steps.open(s); e != Ending::ok) return e;
  install_stop_handlers();
  Batch batch;
  if (Ending e = steps.choose_runs(s, &batch); e != Ending::ok) return e;
  const QueueReport rep = run_batch(s, batch, steps, status);
  return steps.close(s, batch, rep);
}

Ending runner_ending(bool stopped, int failed, int pending) {
  if (stopped) return Ending::stopped;
  return (failed > 0 || pending > 0) ? Ending::failed : Ending::ok;
}

}  // namespace talus
