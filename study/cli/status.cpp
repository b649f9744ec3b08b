#include "study/cli/status.hpp"

#include <cstdio>
#include <map>
#include <set>
#include <vector>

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
              status_word(r.status), x.outcome.c_str(), x.ended_by.empty() ? "" : (", ended by " + x.ended_by).c_str());
  std::printf("%llu settling and %llu collapse steps, %.1f s of wall time on %d thread(s), engine revision %d\n",
              (unsigned long long)x.settle_steps, (unsigned long long)x.steps, r.wall_s, r.threads,
              r.engine_revision);
  if (r.status == RunStatus::failed) std::printf("failed: %s\n", x.failure.c_str());
  if (file_exists(simulate_checkpoint_path(path)))
    std::printf("checkpoint %s: a later run of talus simulate --out %s --force resumes from it\n",
                simulate_checkpoint_path(path).c_str(), path.c_str());
  return r.status == RunStatus::failed ? cli::kExitFailed : cli::kExitOk;  // as for a store: 1 when the run failed
}

namespace {

// What `talus status` reports of a store: its runs by state, the run files not in its campaign, and damage.
struct StoreState {
  bool held = false;                             // a `talus run` or `talus collate` holds the store
  std::set<std::string> in_tasks;                // runs locked by talus submit's array tasks
  std::map<std::string, RunRecord> recs;         // run id -> its run file's header
  std::map<std::string, const RunSpec*> spec_of; // the campaign's runs
  std::vector<std::string> done, stable, failed, running, pending;
  int others = 0;                                // run files of runs not in the campaign
  std::vector<std::string> unreadable;           // run files that do not read, with why
  std::string store_damage;                      // why the store's seal fails, or ""
};

// Reads the run files and the locks, and sorts the campaign's runs by state.
StoreState read_store_state(const StorePaths& paths, const CampaignSpec& c) {
  StoreState st;
  st.held = lock_is_held(paths.lock, paths.dir);
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string w;
    if (auto r = try_read_run_file(paths.runs + "/" + name, false, &w)) st.recs[r->run_id] = *r;
    else st.unreadable.push_back(w);
  }
  if (file_exists(paths.store))
    if (SealCheck seal = check_seal(paths.store); seal.state == SealState::Damaged) st.store_damage = seal.why;
  std::vector<std::string> all_ids;
  for (const auto& r : c.runs) all_ids.push_back(r.id);
  st.in_tasks = runs_running_in_tasks(paths, all_ids);
  std::set<std::string> seen;
  for (const auto& r : c.runs) {
    if (!seen.insert(r.id).second) continue;
    st.spec_of[r.id] = &r;
    auto it = st.recs.find(r.id);
    if (it != st.recs.end()) {
      const RunStatus s = it->second.status;
      (s == RunStatus::done ? st.done : s == RunStatus::stable ? st.stable : st.failed).push_back(r.id);
    } else if ((st.held && file_exists(paths.checkpoint(r.id))) || st.in_tasks.count(r.id)) {
      st.running.push_back(r.id);
    } else {
      st.pending.push_back(r.id);
    }
  }
  for (const auto& [id, rec] : st.recs)
    if (!seen.count(id)) ++st.others;
  return st;
}

// The counts, and who runs the store.
void print_counts_and_runner(const StorePaths& paths, const CampaignSpec& c, const StoreState& st) {
  std::printf("store %s: campaign '%s', %zu runs: %zu done, %zu stable, %zu failed, %zu running, %zu pending\n",
              paths.store.c_str(), c.name.c_str(), st.spec_of.size(), st.done.size(), st.stable.size(),
              st.failed.size(), st.running.size(), st.pending.size());
  if (st.held) {
    const std::string who = lock_holder(paths.lock);
    std::printf("runner: %s\n", who.empty() ? "a talus run that holds the store's folder (its lock file was removed; "
                                              "it writes it again at its next store update)"
                                            : who.c_str());
  }
  else if (!st.in_tasks.empty()) std::printf("runner: talus submit's array tasks (%zu run(s) locked)\n", st.in_tasks.size());
  else std::printf("runner: none (talus run on the campaign resumes it)\n");
  print_slurm_status(paths, cli::console());
}

// The runs that failed, run and wait, by name.
void print_run_lists(const StorePaths& paths, const StoreState& st) {
  auto label = [&](const std::string& id) {
    auto it = st.spec_of.find(id);
    return it == st.spec_of.end() || it->second->label.empty() ? std::string() : " (" + it->second->label + ")";
  };
  if (!st.failed.empty()) {
    std::printf("failed:\n");
    for (const auto& id : st.failed) {
      const RunResult& x = st.recs.at(id).result;
      std::printf("  %s%s: %s: %s\n", id.c_str(), label(id).c_str(), x.outcome.c_str(), x.failure.c_str());
    }
  }
  if (!st.running.empty()) {
    std::printf("running:\n");
    for (const auto& id : st.running) std::printf("  %s%s\n", id.c_str(), label(id).c_str());
  }
  if (!st.pending.empty()) {
    std::printf("pending:\n");
    std::size_t shown = 0;
    for (const auto& id : st.pending) {
      if (++shown > 20) {
        std::printf("  ... and %zu more\n", st.pending.size() - 20);
        break;
      }
      bool ck = file_exists(paths.checkpoint(id));
      std::printf("  %s%s%s\n", id.c_str(), label(id).c_str(), ck ? " [checkpoint: resumes]" : "");
    }
  }
  if (st.others)
    std::printf("%d more run file(s) not in the current campaign text (kept in %s, left out of /summary and the "
                "fits)\n", st.others, paths.runs.c_str());
}

// A damaged file is news: said on stderr.
void report_damage(const StorePaths& paths, const StoreState& st) {
  for (const auto& u : st.unreadable)
    error("damaged or unreadable run file, not counted (the next talus run moves it aside and runs its run "
          "again): " + u);
  if (!st.store_damage.empty())
    error("store " + paths.store + " is damaged: " + st.store_damage + "; `talus collate " + paths.store +
          "` (or the next talus run) rebuilds it from its run files, which are the numbers above");
}

}  // namespace

int cmd_status(const std::string& store) {
  if (auto run = run_file_at(store, nullptr)) return status_of_run_file(store, *run);  // one run file
  const StorePaths paths = StorePaths::of(store);
  std::string why;
  auto c = campaign_of_store(paths, &why);
  if (!c) {
    error(why);
    return kExitInput;
  }
  const StoreState st = read_store_state(paths, *c);
  print_counts_and_runner(paths, *c, st);
  print_run_lists(paths, st);
  report_damage(paths, st);
  // The exit code is 0 only when every run of the campaign is finished and not failed (README: 1 when a run
  // failed or is not finished yet).
  const bool complete = st.failed.empty() && st.running.empty() && st.pending.empty();
  return complete && st.unreadable.empty() && st.store_damage.empty() ? kExitOk : kExitFailed;
}

}  // namespace talus
