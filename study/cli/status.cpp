#include "study/cli/status.hpp"

#include <cstdio>

#include "study/cli/exit_codes.hpp"
#include "study/cli/simulate.hpp"
#include "study/cli/store_argument.hpp"
#include "study/cluster/slurm_store.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/lock.hpp"
#include "study/store/seal.hpp"
#include "study/store/store.hpp"

namespace talus {

using namespace cli;

int status_of_run_file(const std::string& path, const RunRecord& r) {
  const RunResult& x = r.result;
  std::printf("run file %s: run %s (N = %lld, a = %g, Bo = %g, seed %lld): %s (%s%s)\n", path.c_str(),
              r.run_id.c_str(), (long long)r.engine.particles, r.engine.a, r.engine.bo, (long long)r.engine.seed,
              r.status.c_str(), x.outcome.c_str(), x.ended_by.empty() ? "" : (", ended by " + x.ended_by).c_str());
  std::printf("%llu settling and %llu collapse steps, %.1f s of wall time on %d thread(s), engine revision %d\n",
              (unsigned long long)x.settle_steps, (unsigned long long)x.steps, r.wall_s, r.threads,
              r.engine_revision);
  if (r.status == "failed") std::printf("failed: %s\n", x.failure.c_str());
  if (file_exists(simulate_checkpoint_path(path)))
    std::printf("checkpoint %s: a later run of talus simulate --out %s --force resumes from it\n",
                simulate_checkpoint_path(path).c_str(), path.c_str());
  return r.status == "failed" ? cli::kExitFailed : cli::kExitOk;  // as for a store: 1 when the run failed
}

int cmd_status(const std::string& store) {
  if (auto run = run_file_at(store, nullptr)) return status_of_run_file(store, *run);  // one run file
  const StorePaths paths = StorePaths::of(store);
  std::string why;
  auto c = campaign_of_store(paths, &why);
  if (!c) {
    error(why);
    return kExitInput;
  }
  const bool held = lock_is_held(paths.lock, paths.dir);
  std::map<std::string, RunRecord> recs;
  std::vector<std::string> unreadable;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string w;
    if (auto r = try_read_run_file(paths.runs + "/" + name, false, &w)) recs[r->run_id] = *r;
    else unreadable.push_back(w);
  }
  std::string store_damage;
  if (file_exists(paths.store))
    if (SealCheck seal = check_seal(paths.store); seal.state == SealState::Damaged) store_damage = seal.why;
  std::vector<std::string> done, stable, failed, running, pending;
  std::set<std::string> seen;
  std::map<std::string, const RunSpec*> spec_of;
  std::vector<std::string> all_ids;
  for (const auto& r : c->runs) all_ids.push_back(r.id);
  const std::set<std::string> in_tasks = runs_running_in_tasks(paths, all_ids);  // talus submit's array tasks
  for (const auto& r : c->runs) {
    if (!seen.insert(r.id).second) continue;
    spec_of[r.id] = &r;
    auto it = recs.find(r.id);
    if (it != recs.end()) {
      const std::string& s = it->second.status;
      (s == "done" ? done : s == "stable" ? stable : failed).push_back(r.id);
    } else if ((held && file_exists(paths.checkpoint(r.id))) || in_tasks.count(r.id)) {
      running.push_back(r.id);
    } else {
      pending.push_back(r.id);
    }
  }
  int others = 0;
  for (const auto& [id, rec] : recs)
    if (!seen.count(id)) ++others;
  std::printf("store %s: campaign '%s', %zu runs: %zu done, %zu stable, %zu failed, %zu running, %zu pending\n",
              paths.store.c_str(), c->name.c_str(), seen.size(), done.size(), stable.size(), failed.size(),
              running.size(), pending.size());
  if (held) {
    const std::string who = lock_holder(paths.lock);
    std::printf("runner: %s\n", who.empty() ? "a talus run that holds the store's folder (its lock file was removed; "
                                              "it writes it again at its next store update)"
                                            : who.c_str());
  }
  else if (!in_tasks.empty()) std::printf("runner: talus submit's array tasks (%zu run(s) locked)\n", in_tasks.size());
  else std::printf("runner: none (talus run on the campaign resumes it)\n");
  print_slurm_status(paths, cli::console());
  auto label = [&](const std::string& id) {
    auto it = spec_of.find(id);
    return it == spec_of.end() || it->second->label.empty() ? std::string() : " (" + it->second->label + ")";
  };
  if (!failed.empty()) {
    std::printf("failed:\n");
    for (const auto& id : failed)
      std::printf("  %s%s: %s: %s\n", id.c_str(), label(id).c_str(), recs[id].result.outcome.c_str(),
                  recs[id].result.failure.c_str());
  }
  if (!running.empty()) {
    std::printf("running:\n");
    for (const auto& id : running) std::printf("  %s%s\n", id.c_str(), label(id).c_str());
  }
  if (!pending.empty()) {
    std::printf("pending:\n");
    std::size_t shown = 0;
    for (const auto& id : pending) {
      if (++shown > 20) {
        std::printf("  ... and %zu more\n", pending.size() - 20);
        break;
      }
      bool ck = file_exists(paths.checkpoint(id));
      std::printf("  %s%s%s\n", id.c_str(), label(id).c_str(), ck ? " [checkpoint: resumes]" : "");
    }
  }
  if (others)
    std::printf("%d more run file(s) not in the current campaign text (kept in %s, left out of /summary and the "
                "fits)\n", others, paths.runs.c_str());
  // A damaged file is news: said on stderr. The exit code is 0 only when every run of the campaign is
  // finished and not failed (README: 1 when a run failed or is not finished yet).
  for (const auto& u : unreadable)
    error("damaged or unreadable run file, not counted (the next talus run moves it aside and runs its run "
          "again): " + u);
  if (!store_damage.empty())
    error("store " + paths.store + " is damaged: " + store_damage + "; `talus collate " + paths.store +
          "` (or the next talus run) rebuilds it from its run files, which are the numbers above");
  const bool complete = failed.empty() && running.empty() && pending.empty();
  return complete && unreadable.empty() && store_damage.empty() ? kExitOk : kExitFailed;
}

}  // namespace talus
