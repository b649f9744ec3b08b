#include "study/slurm.hpp"
#include "study/cli_common.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "study/campaign_spec.hpp"
#include "study/lock.hpp"
#include "study/progress.hpp"
#include "study/queue.hpp"
#include "study/run_job.hpp"
#include "study/signals.hpp"
#include "study/store.hpp"
#include "study/text.hpp"

namespace fs = std::filesystem;

namespace talus {

namespace {

using namespace cli;  // exit codes, error(), load_campaign_or_report(), lock_or_report()



std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// ---- external commands (sbatch, squeue, scancel, scontrol, sinfo) ----------------------------
std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream in(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(in, dir, ':');) {
    std::string p = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p)) return p;
  }
  return "";
}

struct CommandResult {
  int status = -1;  // exit code; -1 when it could not run or was killed
  std::string out, err;
};

// Runs argv (no shell) and collects its stdout and stderr.
CommandResult run_command(const std::vector<std::string>& argv) {
  CommandResult r;
  int po[2], pe[2];
  if (::pipe2(po, O_CLOEXEC) != 0) return r.err = std::strerror(errno), r;
  if (::pipe2(pe, O_CLOEXEC) != 0) {
    ::close(po[0]);
    ::close(po[1]);
    return r.err = std::strerror(errno), r;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {po[0], po[1], pe[0], pe[1]}) ::close(fd);
    return r.err = std::strerror(errno), r;
  }
  if (pid == 0) {
    ::dup2(po[1], 1);
    ::dup2(pe[1], 2);
    int nul = ::open("/dev/null", O_RDONLY);
    if (nul >= 0) ::dup2(nul, 0);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::string m = "cannot run " + argv[0] + ": " + std::strerror(errno) + "\n";
    ssize_t w = ::write(2, m.data(), m.size());
    (void)w;
    ::_exit(127);
  }
  ::close(po[1]);
  ::close(pe[1]);
  pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) (i == 0 ? r.out : r.err).append(buf, static_cast<std::size_t>(n));
      else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string first_line(const std::string& s) {
  std::string t = trim(s);
  auto nl = t.find('\n');
  return nl == std::string::npos ? t : t.substr(0, nl);
}


std::string absolute_path(const std::string& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

std::string self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("talus") : p.string();
}

// ---- files of the SLURM side of a store -----------------------------------------------------
std::string slurm_dir(const StorePaths& p) { return p.dir + "/slurm"; }
std::string locks_dir(const StorePaths& p) { return p.dir + "/locks"; }
std::string jobs_file(const StorePaths& p) { return slurm_dir(p) + "/jobs.txt"; }

struct JobEntry {
  std::string id, kind;  // kind: "array" | "collate"
  int submission = 0;
};

// <store>.d/slurm/jobs.txt: "<job id> <array|collate> <submission> <tasks|-> <UTC>" a line.
std::vector<JobEntry> read_jobs(const StorePaths& p) {
  std::vector<JobEntry> out;
  auto text = read_file(jobs_file(p));
  if (!text) return out;
  for (const auto& l : lines_of(*text)) {
    std::istringstream in(l);
    JobEntry e;
    if (in >> e.id >> e.kind >> e.submission) out.push_back(e);
  }
  return out;
}

void append_job(const StorePaths& p, const std::string& id, const std::string& kind, int submission,
                const std::string& tasks) {
  std::string text = read_file(jobs_file(p)).value_or("");
  text += id + " " + kind + " " + std::to_string(submission) + " " + tasks + " " + now_utc() + "\n";
  write_file_atomic(jobs_file(p), text);
}

// squeue's states of one job's tasks ("RUNNING", "PENDING", ...); nullopt when squeue failed for
// another reason than the job having left the queue.
std::optional<std::vector<std::string>> squeue_states(const std::string& squeue, const std::string& job,
                                                      std::string* why) {
  auto r = run_command({squeue, "-h", "-r", "-o", "%i %T", "-j", job});
  if (r.status != 0) {
    if (r.err.find("Invalid job id") != std::string::npos) return std::vector<std::string>{};
    if (why) *why = first_line(r.err.empty() ? r.out : r.err);
    return std::nullopt;
  }
  std::vector<std::string> states;
  for (const auto& l : lines_of(r.out)) {
    std::istringstream in(l);
    std::string id, state;
    if (in >> id >> state) states.push_back(state);
  }
  return states;
}

// The run files of the store: run id -> status (unreadable files are not finished runs).
std::map<std::string, std::string> finished_runs(const StorePaths& paths) {
  std::map<std::string, std::string> status;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string why;
    if (auto rec = try_read_run_file(paths.runs + "/" + name, false, &why)) status[rec->run_id] = rec->status;
  }
  return status;
}

bool is_finished(const StorePaths& paths, const std::string& id, bool retry_failed) {
  std::string why;
  auto rec = try_read_run_file(paths.run_file(id), false, &why);
  return rec && !(retry_failed && rec->status == "failed");
}

// An error of the store (belongs to another campaign, not a store): the message, or "".
std::string check_store_identity(const CampaignSpec& c, const StorePaths& paths) {
  try {
    auto id = read_store_identity(paths.store);
    if (id && id->first != c.name)
      return "store " + paths.store + " belongs to campaign '" + id->first + "', not '" + c.name + "' (" + c.file +
             "); give another store with --store PATH or change `store:` in the campaign";
  } catch (const DamagedFile& e) {
    // A damaged copy of this campaign's run files is rebuilt by the collate job; another's is refused.
    auto text = read_file(paths.campaign);
    try {
      if (text && parse_campaign(*text, paths.campaign).name == c.name) return "";
    } catch (const std::exception&) {
    }
    return std::string(e.what()) + "; give another store with --store PATH";
  } catch (const StoreError& e) {
    return std::string(e.what()) + "; give another store with --store PATH";
  }
  return "";
}

// The store's lock held shared by an array task: `talus run` and `talus collate` (exclusive) wait
// for the tasks, the tasks wait (up to `wait_s`) for them.
class SharedStoreLock {
 public:
  SharedStoreLock(const std::string& lock_path, const std::string& folder, const std::string& store,
                  const std::string& who, double wait_s) {
    fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open lock file " + lock_path + ": " + std::strerror(errno));
    const auto t0 = std::chrono::steady_clock::now();
    bool told = false;
    while (::flock(fd_, LOCK_SH | LOCK_NB) != 0) {
      int e = errno;
      if (e != EWOULDBLOCK) {
        ::close(fd_);
        throw std::runtime_error("cannot lock " + lock_path + ": " + std::strerror(e));
      }
      double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::string holder = lock_holder(lock_path);
      if (waited >= wait_s) {
        ::close(fd_);
        throw LockBusy("store " + store + " is in use by a `talus run` or `talus collate`" +
                       (holder.empty() ? std::string() : " (" + holder + ")") + " since more than " +
                       std::to_string(int(wait_s)) +
                       " s; the array tasks cannot share it with a local runner: stop it, then resubmit with "
                       "talus submit. Lock file: " + lock_path);
      }
      if (!told) {
        std::printf("waiting for the store's lock, held by %s\n", holder.empty() ? "another process" : holder.c_str());
        std::fflush(stdout);
        told = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    // The store's folder too, shared (study/lock.hpp): a local runner whose lock file was removed still
    // holds it. A filesystem that refuses to lock a folder leaves the lock file alone to serve.
    dir_fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    while (dir_fd_ >= 0 && ::flock(dir_fd_, LOCK_SH | LOCK_NB) != 0) {
      const int e = errno;
      if (e != EWOULDBLOCK) {
        ::close(dir_fd_);
        dir_fd_ = -1;
        break;
      }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= wait_s) {
        ::close(dir_fd_);
        ::close(fd_);
        throw LockBusy("store " + store + " is in use by a `talus run` or `talus collate` (which holds its folder " +
                       folder + ") since more than " + std::to_string(int(wait_s)) +
                       " s; stop it, then resubmit with talus submit");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    // Informative only (what a refused `talus run` names); tasks may overwrite each other's line.
    if (::ftruncate(fd_, 0) == 0) {
      ssize_t w = ::pwrite(fd_, who.data(), who.size(), 0);
      (void)w;
    }
  }
  ~SharedStoreLock() {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
    if (dir_fd_ >= 0) ::close(dir_fd_);
  }
  SharedStoreLock(const SharedStoreLock&) = delete;
  SharedStoreLock& operator=(const SharedStoreLock&) = delete;

 private:
  int fd_ = -1;
  int dir_fd_ = -1;
};

// HH:MM:SS and the other forms sbatch --time takes: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S.
bool valid_slurm_time(const std::string& t) {
  static const std::regex re(R"(^(\d+|\d+:\d{1,2}|\d+:\d{1,2}:\d{1,2}|\d+-\d+|\d+-\d+:\d{1,2}|\d+-\d+:\d{1,2}:\d{1,2}|UNLIMITED|unlimited|infinite)$)");
  return std::regex_match(t, re);
}

}  // namespace

std::string run_lock_path(const StorePaths& paths, const std::string& run_id) {
  return locks_dir(paths) + "/" + run_id + ".lock";
}

std::set<std::string> runs_running_in_tasks(const StorePaths& paths, const std::vector<std::string>& ids) {
  std::set<std::string> out;
  std::set<std::string> wanted(ids.begin(), ids.end());
  for (const auto& name : list_files(locks_dir(paths), ".lock")) {
    std::string id = name.substr(0, name.size() - 5);
    if (wanted.count(id) && lock_is_held(run_lock_path(paths, id))) out.insert(id);
  }
  return out;
}

void print_slurm_status(const StorePaths& paths) {
  auto jobs = read_jobs(paths);
  if (jobs.empty()) return;
  const std::string squeue = find_in_path("squeue");
  if (squeue.empty()) return;
  int active = 0;
  std::set<std::string> seen;
  for (const auto& j : jobs) {
    if (!seen.insert(j.id).second) continue;
    std::string why;
    auto states = squeue_states(squeue, j.id, &why);
    if (!states) {  // the controller is down or unreachable: say so once
      std::printf("slurm: squeue -j %s failed: %s\n", j.id.c_str(), why.c_str());
      return;
    }
    if (states->empty()) continue;
    ++active;
    std::map<std::string, int> count;
    for (const auto& s : *states) ++count[s];
    std::string text;
    for (const auto& [state, n] : count) text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + state;
    std::printf("slurm: %s job %s (submission %d): %s\n", j.kind.c_str(), j.id.c_str(), j.submission,
                j.kind == "array" ? (text + " task(s)").c_str() : text.c_str());
  }
  if (active == 0)
    std::printf("slurm: none of the %zu job(s) of %s is queued or running\n", seen.size(), jobs_file(paths).c_str());
}

// ---- talus run --task I --tasks M ---------------------------------------------------------------
int cmd_run_task(const TaskOptions& o) {
  if (o.tasks < 1 || o.task < 0 || o.task >= o.tasks) {
    error("--task " + std::to_string(o.task) + " --tasks " + std::to_string(o.tasks) +
          ": an array task needs 0 <= --task < --tasks (talus submit writes them: see <store>.d/slurm/array.sh)");
    return kExitInput;
  }
  auto loaded = load_campaign_or_report(o.campaign);
  if (!loaded) return kExitInput;
  CampaignSpec c = std::move(*loaded);
  if (!o.store.empty()) c.store = o.store;
  if (o.threads > 0) c.threads = o.threads;
  if (o.checkpoint_minutes >= 0) c.checkpoint_minutes = o.checkpoint_minutes;
  const int threads = std::max(1, c.threads);
  int jobs = o.jobs;
  if (jobs <= 0) {
    const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
    jobs = cpus && std::atoi(cpus) > 0 ? std::max(1, std::atoi(cpus) / threads) : default_jobs(threads);
  }
  const StorePaths paths = StorePaths::of(c.store);
  if (std::string why = check_store_identity(c, paths); !why.empty()) {
    error(why);
    return kExitInput;
  }

  // The list of the submission, and this task's share of it.
  std::map<std::string, const RunSpec*> spec_of;
  std::vector<std::string> list;
  for (const auto& r : c.runs)
    if (spec_of.emplace(r.id, &r).second && o.runs_file.empty()) list.push_back(r.id);
  if (!o.runs_file.empty()) {
    auto text = read_file(o.runs_file);
    if (!text) {
      error("cannot read the run list " + o.runs_file + " (--task-runs); resubmit with talus submit");
      return kExitInput;
    }
    int line = 0;
    for (const auto& l : lines_of(*text)) {
      ++line;
      std::string id = trim(l);
      if (id.empty() || id[0] == '#') continue;
      if (!spec_of.count(id)) {
        error(o.runs_file + ":" + std::to_string(line) + ": run " + id + " is not a run of " + c.file +
              " (the campaign changed since talus submit?); resubmit with talus submit");
        return kExitInput;
      }
      list.push_back(id);
    }
  } else {
    std::vector<RunSpec> runs;
    for (const auto& id : list) runs.push_back(*spec_of[id]);
    runs = schedule(std::move(runs), [&](const RunSpec& r) { return file_exists(paths.checkpoint(r.id)); });
    list.clear();
    for (const auto& r : runs) list.push_back(r.id);
  }
  std::vector<std::string> mine;
  for (std::size_t i = 0; i < list.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(o.tasks)) == o.task) mine.push_back(list[i]);

  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const char* aj = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* at = std::getenv("SLURM_ARRAY_TASK_ID");
  const std::string job = aj && at ? std::string("SLURM job ") + aj + "_" + at + " " : std::string();
  const std::string who = "talus run --task " + std::to_string(o.task) + " --tasks " + std::to_string(o.tasks) +
                          " (" + job + "pid " + std::to_string(::getpid()) + " on " + host + " since " + now_utc() +
                          ")\n";

  std::optional<SharedStoreLock> store_lock;
  try {
    paths.create_dirs();
    make_dirs(locks_dir(paths));
    store_lock.emplace(paths.lock, paths.dir, paths.store, who, 60.0);
  } catch (const LockBusy& e) {
    error(e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    error(std::string(e.what()) + "; the array tasks write beside the store: give a store that every node can write");
    return kExitInput;
  }
  install_stop_handlers();

  // Take each run's own lock; a run finished or held elsewhere is skipped.
  std::vector<RunSpec> todo;
  std::vector<std::unique_ptr<StoreLock>> run_locks;
  int already = 0, elsewhere = 0;
  for (const auto& id : mine) {
    if (is_finished(paths, id, o.retry_failed)) {
      ++already;
      continue;
    }
    std::unique_ptr<StoreLock> lock;
    try {
      lock = std::make_unique<StoreLock>(run_lock_path(paths, id), "run " + id);
    } catch (const LockBusy&) {
      ++elsewhere;
      std::string h = lock_holder(run_lock_path(paths, id));
      std::printf("run %s: being run elsewhere (%s): skipped\n", id.c_str(), h.empty() ? "lock held" : h.c_str());
      continue;
    }
    if (is_finished(paths, id, o.retry_failed)) {  // finished between the check and the lock
      ++already;
      continue;
    }
    todo.push_back(*spec_of[id]);
    run_locks.push_back(std::move(lock));
  }
  todo = schedule(std::move(todo), [&](const RunSpec& r) { return file_exists(paths.checkpoint(r.id)); });

  std::printf("talus run %s --task %d --tasks %d (%son %s): campaign '%s' (%s), %zu runs in the list, %zu for this "
              "task: %d finished before, %d running elsewhere, %zu to run, %d job(s) x %d thread(s); run files in "
              "%s (the store is not regenerated here: talus collate %s)\n",
              c.file.c_str(), o.task, o.tasks, job.c_str(), host, c.name.c_str(), c.hash.c_str(), list.size(),
              mine.size(), already, elsewhere, todo.size(), jobs, threads, paths.runs.c_str(), paths.store.c_str());
  std::fflush(stdout);

  SettleLocks settle_locks;
  const JobContext ctx = campaign_context(paths, c.checkpoint_minutes, threads, &stop_requested(), settle_locks);
  QueueReport rep;
  {
    Progress progress(static_cast<int>(mine.size()), already + elsewhere, jobs, nullptr, Progress::stdout_is_tty());
    rep = run_queue(todo, jobs, ctx, progress, nullptr);
  }
  run_locks.clear();
  if (rep.no_space) {
    error(no_space_message(rep.no_space->what()));
    return kExitNoSpace;
  }

  const bool stopped = stop_requested().load();
  int failed = 0, pending = 0;
  for (const auto& r : todo) {
    std::string why;
    auto rec = try_read_run_file(paths.run_file(r.id), false, &why);
    if (!rec) ++pending;
    else if (rec->status == "failed") ++failed;
  }
  std::printf("%s: %d done, %d stable, %d failed; of the %zu runs of this task, %d failed and %d not finished%s\n",
              stopped ? "stopped" : "finished", rep.done, rep.stable, rep.failed, todo.size(), failed, pending,
              stopped ? " (talus submit again runs them, from their checkpoints)" : "");
  if (stopped) return kExitStopped;
  return (failed > 0 || pending > 0) ? kExitFailed : kExitOk;
}

// ---- talus submit -------------------------------------------------------------------------------
int cmd_submit(const SubmitOptions& o) {
  auto loaded = load_campaign_or_report(o.campaign);
  if (!loaded) return kExitInput;
  CampaignSpec c = std::move(*loaded);
  if (!o.store.empty()) {
    if (std::string why = check_store_path(o.store); !why.empty()) {
      error("--store " + o.store + ": " + why);
      return kExitInput;
    }
    c.store = o.store;
  }
  const int threads = o.threads > 0 ? o.threads : std::max(1, c.threads);
  const int cpus = o.cpus_per_task > 0 ? o.cpus_per_task : threads;
  if (threads > cpus) {
    error("each run uses " + std::to_string(threads) + " threads (the campaign's threads: or --threads), more than "
          "--cpus-per-task " + std::to_string(cpus) + ": give --cpus-per-task " + std::to_string(threads) +
          " or more, or fewer threads");
    return kExitInput;
  }
  const int jobs = cpus / threads;
  const int per_task = o.runs_per_task > 0 ? o.runs_per_task : jobs;
  if (!o.time.empty() && !valid_slurm_time(o.time)) {
    error("--time " + o.time + ": not a SLURM time limit; write HH:MM:SS (e.g. --time 12:00:00) or D-HH:MM:SS");
    return kExitInput;
  }
  const std::string store = absolute_path(c.store);
  const StorePaths paths = StorePaths::of(store);
  if (std::string why = check_store_identity(c, paths); !why.empty()) {
    error(why);
    return kExitInput;
  }

  // SLURM's commands.
  const std::string sbatch = find_in_path("sbatch");
  if (sbatch.empty() && !o.dry_run) {
    error("sbatch is not on PATH: talus submit needs SLURM (on a cluster: `module load slurm` or ask its admins; on "
          "Debian: apt-get install slurm-wlm). To run the campaign on this machine instead: talus run " + c.file +
          (o.store.empty() ? "" : " --store " + o.store) + " (talus submit --dry-run writes the job scripts anyway)");
    return kExitInput;
  }
  if (!o.partition.empty()) {
    const std::string scontrol = find_in_path("scontrol"), sinfo = find_in_path("sinfo");
    std::string known;
    if (!sinfo.empty()) {
      auto r = run_command({sinfo, "-h", "-o", "%R"});
      std::set<std::string> names;
      for (const auto& l : lines_of(r.out))
        if (!trim(l).empty()) names.insert(trim(l));
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    }
    bool missing = false, unreachable = false;
    std::string said;
    if (!scontrol.empty()) {
      auto r = run_command({scontrol, "show", "partition", o.partition});
      said = first_line(r.err.empty() ? r.out : r.err);
      missing = r.status != 0 && said.find("not found") != std::string::npos;
      unreachable = r.status != 0 && !missing;
    } else if (!sinfo.empty()) {
      auto r = run_command({sinfo, "-h", "-p", o.partition});
      said = first_line(r.err);
      unreachable = r.status != 0;
      missing = !unreachable && trim(r.out).empty();
    }
    if (missing) {
      error("--partition " + o.partition + ": no such partition on this cluster" +
            (said.empty() ? std::string() : " (" + said + ")") +
            (known.empty() ? std::string("; sinfo -s lists the partitions")
                           : "; the partitions are: " + known + " (sinfo -s)"));
      return kExitInput;
    }
    if (unreachable) {
      std::string m = "cannot check --partition " + o.partition + " with SLURM (" + said +
                      "); is slurmctld up and SLURM_CONF right? (scontrol ping)";
      if (!o.dry_run) {
        error(m);
        return kExitInput;
      }
      std::printf("warning: %s\n", m.c_str());
    }
  }

  // The store's directory must be writable (the tasks write there, the collate job too).
  const std::string sdir = slurm_dir(paths);
  try {
    paths.create_dirs();
    make_dirs(sdir + "/logs");
    make_dirs(locks_dir(paths));
    const std::string probe = sdir + "/.write-test";
    write_file_atomic(probe, "talus submit\n");
    remove_file(probe);
  } catch (const std::exception& e) {
    error(std::string("the store ") + store + " cannot be written: " + e.what() +
          "; the array tasks write their runs beside it: give --store PATH on a filesystem every node can write "
          "(e.g. your home or project directory)");
    return kExitInput;
  }
  for (const char* local : {"/tmp/", "/var/tmp/", "/dev/shm/"})
    if (store.rfind(local, 0) == 0)
      std::printf("warning: the store %s is under %s, which compute nodes do not usually share: fine on one machine, "
                  "not on a cluster\n", store.c_str(), local);
  if (lock_is_held(paths.lock, paths.dir)) {
    std::string h = lock_holder(paths.lock);
    error("store " + store + " is in use by a `talus run` or `talus collate`" + (h.empty() ? "" : " (" + h + ")") +
          "; wait for it to finish or stop it (Ctrl-C), then submit");
    return kExitInput;
  }

  // What is left to run, in queue order (checkpointed runs first, one run of each settled column first).
  auto finished = finished_runs(paths);
  std::vector<RunSpec> pending;
  std::set<std::string> ids;
  int failed_before = 0;
  for (const auto& r : c.runs) {
    if (!ids.insert(r.id).second) continue;
    auto it = finished.find(r.id);
    if (it == finished.end()) pending.push_back(r);
    else if (it->second == "failed") ++failed_before;
  }
  write_file_atomic(paths.campaign, c.text);  // what talus collate reads
  if (pending.empty()) {
    std::printf("campaign '%s': all %zu runs are finished (%d failed); nothing to submit. Collate: talus collate %s\n",
                c.name.c_str(), ids.size(), failed_before, store.c_str());
    return kExitOk;
  }
  pending = schedule(std::move(pending), [&](const RunSpec& r) { return file_exists(paths.checkpoint(r.id)); });
  const int n_runs = static_cast<int>(pending.size());
  const int tasks = (n_runs + per_task - 1) / per_task;

  int submission = 1;
  for (const auto& j : read_jobs(paths)) submission = std::max(submission, j.submission + 1);
  const std::string sub = std::to_string(submission);
  const std::string campaign_copy = sdir + "/campaign-" + sub + ".yaml";
  const std::string runs_file = sdir + "/runs-" + sub + ".txt";
  const std::string array_sh = sdir + "/array.sh", collate_sh = sdir + "/collate.sh";
  const std::string talus = self_executable();
  const std::string cwd = fs::current_path().string();
  const std::string array_arg =
      "--array=0-" + std::to_string(tasks - 1) + (o.max_parallel > 0 ? "%" + std::to_string(o.max_parallel) : "");

  std::string list;
  for (const auto& r : pending) list += r.id + "\n";

  auto header = [&](const std::string& job_name, const std::string& output, int job_cpus) {
    std::string h;
    h += "#SBATCH --job-name=" + job_name + "\n";
    h += "#SBATCH --cpus-per-task=" + std::to_string(job_cpus) + "\n";
    if (!o.partition.empty()) h += "#SBATCH --partition=" + o.partition + "\n";
    if (!o.time.empty()) h += "#SBATCH --time=" + o.time + "\n";
    h += "#SBATCH --output=" + output + "\n";
    h += "#SBATCH --open-mode=append\n";
    return h;
  };
  auto setup = [&] {
    std::string s = "cd " + shell_quote(cwd) + "\n";
    for (const auto& l : o.setup) s += l + "\n";
    return s;
  };
  std::string command_line = "talus submit " + shell_quote(c.file);
  if (!o.store.empty()) command_line += " --store " + shell_quote(o.store);
  if (!o.partition.empty()) command_line += " --partition " + o.partition;
  if (!o.time.empty()) command_line += " --time " + o.time;
  if (o.cpus_per_task > 0) command_line += " --cpus-per-task " + std::to_string(o.cpus_per_task);
  if (o.threads > 0) command_line += " --threads " + std::to_string(o.threads);
  if (o.runs_per_task > 0) command_line += " --runs-per-task " + std::to_string(o.runs_per_task);
  if (o.max_parallel > 0) command_line += " --max-parallel " + std::to_string(o.max_parallel);
  for (const auto& l : o.setup) command_line += " --setup " + shell_quote(l);

  char desc[1024];
  std::snprintf(desc, sizeof desc,
                "# %d of the %zu runs were not finished at submission; they are listed, in queue order, in\n"
                "#   %s\n"
                "# Array task I (of %d) runs the lines i with i mod %d = I, %d at once with %d thread(s) each.\n"
                "# A run already finished (by another task, or by a local `talus run`) is skipped, a run held by\n"
                "# another task (<store>.d/locks/<run_id>.lock) is skipped, a run with a checkpoint resumes from it.\n"
                "# Each finished run is written atomically to %s/<run_id>.h5; the collate job\n"
                "# (collate.sh, --dependency=afterany) then rebuilds the store. Stopped by scancel or the time\n"
                "# limit (SIGTERM), a task checkpoints its runs; `%s` again runs what is left.\n",
                n_runs, ids.size(), runs_file.c_str(), tasks, tasks, jobs, threads, paths.runs.c_str(),
                command_line.c_str());

  std::string array_script = "#!/bin/bash\n";
  array_script += "# Written by `" + command_line + "` on " + now_utc() + " (submission " + sub + ")\n";
  array_script += "# campaign '" + c.name + "' (" + c.hash + "), store " + store + "\n";
  array_script += desc;
  array_script += "# Submitted as: sbatch " + array_arg + " " + array_sh + "\n";
  array_script += header("talus-" + c.name, sdir + "/logs/array-%A_%a.out", cpus);
  array_script += "set -eu\n" + setup();
  array_script += "export OMP_NUM_THREADS=" + std::to_string(threads) + "\n";
  array_script += "exec " + shell_quote(talus) + " run " + shell_quote(campaign_copy) + " --store " +
                  shell_quote(store) + " --task \"$SLURM_ARRAY_TASK_ID\" --tasks " + std::to_string(tasks) +
                  " --task-runs " + shell_quote(runs_file) + " --jobs " + std::to_string(jobs) + " --threads " +
                  std::to_string(threads) + "\n";

  std::string collate_script = "#!/bin/bash\n";
  collate_script += "# Written by `" + command_line + "` on " + now_utc() + " (submission " + sub + ")\n";
  collate_script += "# campaign '" + c.name + "' (" + c.hash + "), store " + store + "\n";
  collate_script += "# Runs after the array job(s) of the store end in any way (--dependency=afterany): rebuilds the\n"
                    "# store from " + paths.runs + "/*.h5 and shows what is finished.\n";
  collate_script += "# Submitted as: sbatch --dependency=afterany:<array job id> " + collate_sh + "\n";
  collate_script += header("talus-" + c.name + "-collate", sdir + "/logs/collate-%j.out", 1);
  collate_script += "set -u\n" + setup();
  collate_script += shell_quote(talus) + " collate " + shell_quote(store) + "\nrc=$?\n";
  collate_script += shell_quote(talus) + " status " + shell_quote(store) + "\nexit $rc\n";

  try {
    write_file_atomic(campaign_copy, c.text);
    write_file_atomic(runs_file, list);
    write_file_atomic(array_sh, array_script);
    write_file_atomic(collate_sh, collate_script);
    ::chmod(array_sh.c_str(), 0755);
    ::chmod(collate_sh.c_str(), 0755);
  } catch (const std::exception& e) {
    error(std::string("cannot write the job scripts: ") + e.what());
    return kExitInput;
  }

  std::vector<std::string> pending_ids;
  for (const auto& r : pending) pending_ids.push_back(r.id);
  const std::size_t busy = runs_running_in_tasks(paths, pending_ids).size();
  std::printf("talus submit %s: campaign '%s' (%s), %zu runs: %zu finished, %d to run in %d array task(s) of up to "
              "%d run(s), %d at once x %d thread(s) per task%s\n",
              c.file.c_str(), c.name.c_str(), c.hash.c_str(), ids.size(), ids.size() - n_runs, n_runs, tasks,
              per_task, jobs, threads,
              o.max_parallel > 0 ? (", at most " + std::to_string(o.max_parallel) + " task(s) at once").c_str() : "");
  if (busy > 0)
    std::printf("%zu of them are running in tasks of an earlier submission now: the new tasks skip them while they "
                "run, and run them if they stop unfinished\n", busy);
  std::printf("job scripts: %s, %s\n", array_sh.c_str(), collate_sh.c_str());
  if (o.dry_run) {
    std::printf("dry run: would submit\n  sbatch --parsable %s %s\n  sbatch --parsable "
                "--dependency=afterany:<array job id> %s\n",
                array_arg.c_str(), array_sh.c_str(), collate_sh.c_str());
    return kExitOk;
  }

  // Earlier submissions: arrays still queued or running are waited for by the new collate job,
  // collate jobs still pending are cancelled (the new one collates everything).
  const std::string squeue = find_in_path("squeue"), scancel = find_in_path("scancel");
  std::vector<std::string> active_arrays, pending_collates;
  if (!squeue.empty()) {
    for (const auto& j : read_jobs(paths)) {
      auto states = squeue_states(squeue, j.id, nullptr);
      if (!states || states->empty()) continue;
      if (j.kind == "array") active_arrays.push_back(j.id);
      else if (std::all_of(states->begin(), states->end(), [](const std::string& s) { return s == "PENDING"; }))
        pending_collates.push_back(j.id);
    }
  }

  auto submit = [&](const std::vector<std::string>& args, std::string* jobid) {
    std::vector<std::string> argv = {sbatch, "--parsable"};
    argv.insert(argv.end(), args.begin(), args.end());
    auto r = run_command(argv);
    std::string out = first_line(r.out);
    *jobid = out.substr(0, out.find(';'));
    if (r.status != 0 || jobid->empty() || jobid->find_first_not_of("0123456789") != std::string::npos) {
      std::string cmd;
      for (const auto& a : argv) {
        if (!cmd.empty()) cmd += ' ';
        cmd += shell_quote(a);
      }
      error("sbatch refused the job: " + trim(r.err.empty() ? r.out : r.err) + " (command: " + cmd + ")");
      return false;
    }
    return true;
  };
  std::string array_id, collate_id;
  if (!submit({array_arg, array_sh}, &array_id)) return kExitInput;
  append_job(paths, array_id, "array", submission, std::to_string(tasks));
  for (const auto& id : pending_collates) {
    if (!scancel.empty()) run_command({scancel, id});
    std::printf("cancelled the pending collate job %s of an earlier submission (the new one collates everything)\n",
                id.c_str());
  }
  std::string dep = "--dependency=afterany:" + array_id;
  for (const auto& id : active_arrays) dep += ":" + id;
  if (!submit({dep, collate_sh}, &collate_id)) {
    error("the array job " + array_id + " is submitted; collate by hand when it ends: talus collate " + store);
    return kExitInput;
  }
  append_job(paths, collate_id, "collate", submission, "-");
  std::printf("submitted array job %s (%d task(s)) and collate job %s (after %s)\n", array_id.c_str(), tasks,
              collate_id.c_str(), dep.substr(std::string("--dependency=afterany:").size()).c_str());
  std::printf("follow: talus status %s   (squeue -j %s,%s; logs in %s/logs/)\n", store.c_str(), array_id.c_str(),
              collate_id.c_str(), sdir.c_str());
  return kExitOk;
}

}  // namespace talus
