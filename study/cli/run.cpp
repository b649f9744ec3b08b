#include "study/cli/run.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "study/store/campaign_change.hpp"
#include "study/cli/exit_codes.hpp"
#include "study/cli/terminal.hpp"
#include "study/campaign/fidelity.hpp"
#include "study/store/lock.hpp"
#include "study/queue/stop_signals.hpp"
#include "study/cluster/array_task.hpp"
#include "study/store/store.hpp"
#include "study/store/store_owner.hpp"
#include "study/store/summary.hpp"
#include "study/common/text.hpp"

namespace talus {

namespace {

using namespace cli;  // exit codes, error(), refuse(), lock_or_report()

using Clock = std::chrono::steady_clock;

// Status of every run file of the store (run id -> status), moving unreadable ones aside.
std::map<std::string, RunStatus> scan_run_files(const StorePaths& paths, Logger* log) {
  std::map<std::string, RunStatus> status;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string path = paths.runs + "/" + name, why;
    bool unsealed = false;
    auto rec = try_read_run_file(path, false, &why, &unsealed);
    if (!rec && unsealed) {  // not a result, left where it is; its run runs again (and replaces it)
      const std::string m = "warning: " + why + " (the run will run again)";
      error(m);
      if (log) log->line(m);
      continue;
    }
    if (!rec) {
      const std::string aside = set_aside(path);
      std::string m = "warning: " + why + (aside.empty() ? "" : "; moved to " + aside) + " (the run will run again)";
      error(m);
      if (log) log->line(m);
      continue;
    }
    status[rec->run_id] = rec->status;
  }
  return status;
}

// Removes temporaries of interrupted writes (only under the lock: nobody else writes here).
void remove_stale_temporaries(const StorePaths& paths) {
  for (const auto* dir : {&paths.runs, &paths.checkpoints, &paths.settled})
    for (const auto& name : list_files(*dir, ".tmp")) remove_file(*dir + "/" + name);
  remove_file(paths.store_tmp);
  const std::filesystem::path store(paths.store);
  const std::string dir = store.parent_path().empty() ? "." : store.parent_path().string();
  const std::string prefix = store.filename().string() + ".";  // <store>.<pid>-<n>.tmp (campaign.yaml is in .d)
  for (const auto& name : list_files(dir, ".tmp"))
    if (name.rfind(prefix, 0) == 0) remove_file(dir + "/" + name);
}

// The folder the store is in (only results/ is made: `store:` checks that any other exists).
Ending make_store_folder(const StorePaths& paths) {
  const std::filesystem::path parent = std::filesystem::path(paths.store).parent_path();
  try {
    make_dirs(parent.empty() ? "." : parent.string());
  } catch (const NoSpace& e) {
    error(no_space_message(e.what()));
    return Ending::no_space;
  } catch (const std::exception& e) {
    error(e.what());
    return Ending::bad_input;
  }
  return Ending::ok;
}

// `talus run` on this machine: the store's lock held alone, the campaign's log, and the store
// regenerated from the run files as runs finish.
class LocalRun : public RunnerSteps {
 public:
  explicit LocalRun(const RunOptions& o) : o_(o) {}

  int jobs(const CampaignSpec& c, int threads) const override { return c.jobs > 0 ? c.jobs : default_jobs(threads); }

  Ending open(const Runner& s) override {
    std::string damage;
    if (std::string why = check_store_owner(s.campaign, s.paths, &damage); !why.empty()) return talus::refuse(console(), why);
    if (!damage.empty()) {
      rebuild_note_ = damage + "; rebuilding it from its run files";
      error("warning: " + rebuild_note_);
    }
    if (std::string why = store_write_problem(s.paths); !why.empty()) return talus::refuse(console(), why);
    // Input is good: from here on the store is ours to write.
    if (Ending e = make_store_folder(s.paths); e != Ending::ok) return e;
    return lock_or_report(lock_, s.paths.lock, s.paths.store, s.paths.dir) ? Ending::ok : Ending::bad_input;
  }

  Ending choose_runs(const Runner& s, Batch* batch) override {
    if (Ending e = start_log(s); e != Ending::ok) return e;
    remove_stale_temporaries(s.paths);
    try {  // a store without its run files (copied without x.d/): its runs are written back, not lost
      std::string note;
      const auto restored = restore_run_files(s.paths, s.campaign.name, &note);
      if (!restored.empty())
        say("restored " + std::to_string(restored.size()) + " run file(s) from the store into " + s.paths.runs +
            " (their runs are finished; the store holds no snapshots, so the restored files have none)");
      if (!note.empty()) say("warning: " + note);
    } catch (const NoSpace& e) {
      return stop_for_space(e);
    }
    finished_ = scan_run_files(s.paths, &*log_);
    pick_unfinished(s, batch);
    remove_leftover_checkpoints(s.paths);
    batch->runs = queue_order(std::move(batch->runs), s.paths, s.jobs, s.campaign.order == "listed");
    try {
      regenerate(s);
    } catch (const NoSpace& e) {
      return stop_for_space(e);
    }
    say_header(s, *batch);
    return Ending::ok;
  }

  void say(const std::string& line) override {
    std::printf("%s\n", line.c_str());
    flush_stdout();  // (a closed stdout is a stop request)
    log_->line(line);
  }
  Logger* log() override { return &*log_; }

  // Regenerating copies every run: while runs finish it is done at most every 10 s, and never
  // for more than a tenth of the time (a store of hundreds of large runs takes a while to copy).
  std::function<void(const RunRecord&)> after_each_run() override {
    return [this, last = Clock::now()](const RunRecord&) mutable {
      if (std::chrono::duration<double>(Clock::now() - last).count() < regen_interval_) return;
      regenerate(*runner_);
      last = Clock::now();
    };
  }

  Ending close(const Runner& s, const Batch&, const QueueReport& report) override {
    QueueReport rep = report;
    try {
      regenerate(s);
    } catch (const NoSpace& e) {
      if (!rep.no_space) rep.no_space = e;
    }
    if (rep.no_space) return stop_for_space(*rep.no_space);
    if (rep.no_memory) {
      const std::string m = no_memory_message(*rep.no_memory);
      error(m);
      log_->line("stopped: " + m);
      return Ending::no_memory;
    }
    return say_tail(s, rep);
  }

 private:
  // The log, the campaign text beside the store (and how it differs from the last one's).
  Ending start_log(const Runner& s) {
    runner_ = &s;
    try {
      s.paths.create_dirs();
      log_.emplace(s.paths.log);
      change_ = note_campaign_change(s.paths, s.campaign);  // (reads the text it replaces)
      write_file_atomic(s.paths.campaign, s.campaign.text);
    } catch (const NoSpace& e) {
      error(no_space_message(e.what()));
      return Ending::no_space;
    }
    if (!rebuild_note_.empty()) log_->line("warning: " + rebuild_note_);
    return Ending::ok;
  }

  // The campaign's runs without a run file (or, with --retry-failed, with a failed one).
  void pick_unfinished(const Runner& s, Batch* batch) {
    for (const auto& r : s.campaign.runs) {
      if (!ids_.insert(r.id).second) continue;
      auto it = finished_.find(r.id);
      if (it == finished_.end() || (o_.retry_failed && it->second == RunStatus::failed)) batch->runs.push_back(r);
      else ++batch->before;
    }
    batch->total = static_cast<int>(ids_.size());
  }

  // Checkpoints of runs that have a run file are left-overs of a kill just after the result was written.
  void remove_leftover_checkpoints(const StorePaths& paths) {
    for (const auto& name : list_files(paths.checkpoints, ".ckpt")) {
      std::string id = name.substr(0, name.size() - 5);
      if (finished_.count(id) && !(o_.retry_failed && finished_[id] == RunStatus::failed))
        remove_file(paths.checkpoints + "/" + name);
    }
  }

  void regenerate(const Runner& s) {
    auto t0 = Clock::now();
    lock_->refresh();  // the lock file's name again, if someone removed it (the folder's lock holds anyway)
    auto rep = regenerate_store(s.paths, s.campaign, compute_fits);
    for (const auto& w : rep.skipped) {
      error("warning: " + w + " (the run will run again)");
      log_->line("warning: " + w + " (the run will run again)");
    }
    regen_interval_ = std::max(10.0, 10.0 * std::chrono::duration<double>(Clock::now() - t0).count());
  }

  // A full disk: say what could not be written, keep everything as it was, exit 75.
  Ending stop_for_space(const NoSpace& e) {
    const std::string m = no_space_message(e.what());
    error(m);
    log_->line("stopped: " + m);
    return Ending::no_space;
  }

  void say_header(const Runner& s, const Batch& batch) {
    const CampaignSpec& c = s.campaign;
    char head[512];
    std::snprintf(head, sizeof head,
                  "talus run %s: campaign '%s' (%s), %zu runs: %d finished before, %zu to run, %d job(s) x %d "
                  "thread(s); store %s, log %s",
                  c.file.c_str(), c.name.c_str(), c.hash.c_str(), ids_.size(), batch.before, batch.runs.size(), s.jobs,
                  s.threads, s.paths.store.c_str(), s.paths.log.c_str());
    say(head);
    if (change_.changed) {
      say("the campaign text differs from the one this store was last run with (kept as " + change_.earlier_copy +
          "):");
      for (const auto& l : change_.lines) say("  " + l);
    }
    if (const auto outside = runs_outside(s.paths, c); !outside.empty())
      say(std::to_string(outside.size()) + " finished run(s) in " + s.paths.runs +
          " are not in this campaign: their run files are kept, but they are left out of the store's /summary and "
          "its fits (the store belongs to one campaign text; run the earlier text again to bring them back)");
    if (c.fidelity != "reference") say("fidelity " + c.fidelity + ": " + find_fidelity(c.fidelity)->summary);
    warn_of_oversubscription(s);
    flush_stdout();
  }

  void warn_of_oversubscription(const Runner& s) {
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    if (cores <= 0 || s.jobs * s.threads <= cores) return;
    say("warning: " + std::to_string(s.jobs) + " jobs x " + std::to_string(s.threads) + " threads = " +
        std::to_string(s.jobs * s.threads) + " exceeds the " + std::to_string(cores) +
        " cores: runs will be slower than they need be (use --jobs " + std::to_string(std::max(1, cores / s.threads)) +
        ")");
  }

  Ending say_tail(const Runner& s, const QueueReport& rep) {
    const bool stopped = stop_requested().load();
    finished_ = scan_run_files(s.paths, &*log_);
    int failed = 0, pending = 0;
    for (const auto& id : ids_) {
      auto it = finished_.find(id);
      if (it == finished_.end()) ++pending;
      else if (it->second == RunStatus::failed) ++failed;
    }
    char tail[512];
    std::snprintf(tail, sizeof tail,
                  "%s: %d done, %d stable, %d failed since this command started; campaign: %zu runs, %d failed, %d not finished%s",
                  stopped ? "stopped" : "finished", rep.done, rep.stable, rep.failed, ids_.size(), failed, pending,
                  stopped ? " (run the same command again to resume)" : "");
    std::string line = tail;
    if (stopped && stop_signal() > 0)  // what asked to stop: a signal, or a closed stdout (SIGPIPE)
      line += stop_signal() == SIGPIPE ? std::string(" [stopped: stdout was closed]")
                                       : std::string(" [stopped by SIG") + sigabbrev_np(stop_signal()) + "]";
    std::printf("%s\nsummary: talus summary %s\n", line.c_str(), s.paths.store.c_str());
    flush_stdout();
    if (stopped && stop_signal() == SIGPIPE) std::fprintf(stderr, "talus: %s\n", line.c_str());  // (stdout is gone)
    log_->line(line);
    return runner_ending(stopped, failed, pending);
  }

  const RunOptions& o_;
  const Runner* runner_ = nullptr;
  std::string rebuild_note_;  // a damaged store of this campaign: rebuilt from its run files
  std::optional<StoreLock> lock_;
  std::optional<Logger> log_;
  CampaignChange change_;
  std::map<std::string, RunStatus> finished_;  // run id -> status of the run files
  std::set<std::string> ids_;                    // the campaign's distinct runs
  double regen_interval_ = 10.0;
};

}  // namespace

// Why `talus run` could not write the store's files, or "": every folder and file of the store that
// exists must be writable (as root, access() still sees a read-only file system). Checked before any
// work, so that a read-only folder is bad input (exit 2), not a run that fails half-way (exit 1).
std::string store_write_problem(const StorePaths& paths) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path dir = fs::path(paths.store).parent_path();
  if (dir.empty()) dir = ".";
  while (!fs::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
  std::vector<std::pair<std::string, bool>> need = {{dir.string(), true}};  // (path, is a folder)
  for (const auto* d : {&paths.dir, &paths.runs, &paths.checkpoints, &paths.settled}) need.push_back({*d, true});
  for (const auto* f : {&paths.store, &paths.lock, &paths.log, &paths.campaign}) need.push_back({*f, false});
  // The files opened in place (lock, log) are never links: a link planted there would have talus empty
  // or append to its target. None of them may be anything but a regular file (a FIFO would block, a
  // device be replaced).
  for (const auto* f : {&paths.lock, &paths.log})
    if (fs::is_symlink(*f, ec))
      return "the file " + *f + " is a symbolic link: talus writes its lock and log files only as its own regular "
             "files; remove the link (rm " + shell_quote(*f) + ") or give another store with --store PATH";
  for (const auto* f : {&paths.store, &paths.lock, &paths.log, &paths.campaign})
    if (std::string why = not_a_regular_file(*f); !why.empty()) return "the file " + *f + " " + why;
  for (const auto* f : {&paths.lock, &paths.log}) {
    struct stat st;
    if (::lstat(f->c_str(), &st) == 0 && st.st_nlink > 1)
      return "the file " + *f + " has other hard links (it is another file too, which talus would empty or append "
             "to): remove it (rm " + shell_quote(*f) + ")";
  }
  for (const auto& [path, folder] : need) {
    if (!fs::exists(path, ec)) continue;
    if (::access(path.c_str(), folder ? (W_OK | X_OK) : W_OK) == 0) continue;
    const std::string why = std::strerror(errno);
    return std::string(folder ? "cannot write in the folder " : "cannot write the file ") + path + " (" + why +
           "); the store's files must be writable: make it writable (chmod u+w " + shell_quote(path) +
           ") or give another store with --store PATH";
  }
  return "";
}

int cmd_run(const RunOptions& o) {
  StreamStatus status(stdout);
  if (o.is_task()) return exit_code(run_array_task(o, console(), status));
  LocalRun steps(o);
  return exit_code(run_campaign(o, steps, console(), status));
}

}  // namespace talus
