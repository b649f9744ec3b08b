#include "study/slurm.hpp"
#include "study/run_limits.hpp"
#include "study/cli_common.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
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

#include "study/campaign_runner.hpp"
#include "study/campaign_spec.hpp"
#include "study/lock.hpp"
#include "study/queue.hpp"
#include "study/signals.hpp"
#include "study/store_owner.hpp"
#include "study/campaign_change.hpp"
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
  bool timed_out = false;  // killed after client_timeout_s() without an answer
  std::string out, err;
};

// How long a SLURM client (sbatch, squeue, scontrol, sacct, sinfo, scancel) may take to answer:
// TALUS_SLURM_TIMEOUT seconds (a number > 0), else 30 s. A controller that does not answer makes
// the clients wait for ever; Talus stops waiting and says so.
double client_timeout_s() {
  const char* v = std::getenv("TALUS_SLURM_TIMEOUT");
  if (v && *v) {
    char* end = nullptr;
    const double s = std::strtod(v, &end);
    if (end && *end == '\0' && s > 0 && s <= 86400) return s;
  }
  return 30.0;
}

// Runs argv (no shell) and collects its stdout and stderr; after client_timeout_s() the command and
// its children (its own process group) are killed, and timed_out is set.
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
    ::setpgid(0, 0);  // a group of its own: a timeout kills the client's children too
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
  ::setpgid(pid, pid);  // (also here: whichever runs first)
  ::close(po[1]);
  ::close(pe[1]);
  pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[4096];
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(client_timeout_s()));
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      r.timed_out = true;
      break;
    }
    if (::poll(fds, 2, static_cast<int>(std::min<long long>(left.count(), 1000))) < 0) {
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
  if (!r.timed_out) {  // the pipes closed: it has exited, or will at once (or it closed them and hangs)
    while (std::chrono::steady_clock::now() < deadline) {
      const pid_t w = ::waitpid(pid, &st, WNOHANG);
      if (w == pid) {
        r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        return r;
      }
      if (w < 0 && errno != EINTR) return r;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    r.timed_out = true;
  }
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  r.status = -1;
  char secs[32];
  std::snprintf(secs, sizeof secs, "%g", client_timeout_s());
  r.err = argv[0] + " did not answer within " + secs +
          " s and was stopped (is the SLURM controller up? `scontrol ping` tells; TALUS_SLURM_TIMEOUT=SECONDS "
          "waits longer)";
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

// The store's lock held shared by an array task: `talus run` and `talus collate` (exclusive) wait
// for the tasks, the tasks wait (up to `wait_s`) for them.
class SharedStoreLock {
 public:
  SharedStoreLock(const std::string& lock_path, const std::string& folder, const std::string& store,
                  const std::string& who, double wait_s) {
    fd_ = open_lock_file(lock_path);
    if (fd_ < 0) throw std::runtime_error(lock_open_error(lock_path, errno));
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

// ---- the site's sbatch options: --account, --mem, --qos, --constraint, --sbatch LINE -------------
// One --sbatch value as the option it stands for: "--gres=gpu:1", "gres=gpu:1" (the form a command line
// passes without '='), "#SBATCH --gres=gpu:1" all give "--gres=gpu:1".
std::string sbatch_option(const std::string& value) {
  std::string v = trim(value);
  if (v.rfind("#SBATCH", 0) == 0) v = trim(v.substr(7));
  if (!v.empty() && v[0] != '-') v = "--" + v;
  return v;
}

// The lines each job script carries for them, after Talus's own #SBATCH lines (sbatch reads #SBATCH
// lines up to the first command, and a later line overrides an earlier one: --sbatch has the last word).
std::string site_sbatch_lines(const SubmitOptions& o) {
  std::string h;
  if (!o.account.empty()) h += "#SBATCH --account=" + o.account + "\n";
  if (!o.qos.empty()) h += "#SBATCH --qos=" + o.qos + "\n";
  if (!o.mem.empty()) h += "#SBATCH --mem=" + o.mem + "\n";
  if (!o.constraint.empty()) h += "#SBATCH --constraint=" + o.constraint + "\n";
  for (const auto& l : o.sbatch) h += "#SBATCH " + sbatch_option(l) + "\n";
  return h;
}

// The same options as `talus submit` words (for the command line the scripts quote).
std::string site_options_text(const SubmitOptions& o) {
  std::string t;
  for (const auto& [flag, v] : {std::pair<const char*, const std::string*>{"--account", &o.account},
                                {"--mem", &o.mem}, {"--qos", &o.qos}, {"--constraint", &o.constraint}})
    if (!v->empty()) t += std::string(" ") + flag + " " + shell_quote(*v);
  for (const auto& l : o.sbatch) t += " --sbatch " + shell_quote(l);
  return t;
}

// "" or the message for a site option that would break the job script or that sbatch would refuse.
std::string check_site_options(const SubmitOptions& o) {
  for (const auto& [flag, v] : {std::pair<const char*, const std::string*>{"--account", &o.account},
                                {"--qos", &o.qos}, {"--constraint", &o.constraint}}) {
    if (std::string c = control_byte_in(*v); !c.empty())
      return std::string(flag) + ": holds " + c + "; give one line of printable text (it becomes one #SBATCH line "
             "of the job script)";
    if (!v->empty() && v->find_first_of(" \t") != std::string::npos)
      return std::string(flag) + " " + shell_quote(*v) + ": no blanks in a SLURM " + (flag + 2) + " name";
  }
  static const std::regex mem(R"(^[0-9]+([KMGT]B?)?$)", std::regex::icase);
  if (!o.mem.empty() && !std::regex_match(o.mem, mem))
    return "--mem " + shell_quote(o.mem) + ": not a SLURM memory size; write a number with an optional unit K, M, G or T (e.g. "
           "--mem 4G, or --mem 4000 for megabytes)";
  for (const auto& l : o.sbatch) {
    const std::string line = trim(l);
    if (std::string c = control_byte_in(l); !c.empty())
      return "--sbatch " + shell_quote(l) + ": holds " + c +
             "; one line of printable text each (repeat --sbatch for more lines)";
    const std::string opt = sbatch_option(line);
    if (opt.size() < 2 || opt == "--" || opt.find_first_of(" \t") == 2)
      return "--sbatch " + shell_quote(l) + ": an sbatch option, e.g. --sbatch mail-type=END or --sbatch=--gres=gpu:1";
  }
  return "";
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
namespace {

// The run ids of the submission's list (--task-runs FILE), or of the campaign in queue order: "" or
// why the list cannot be read.
std::string submission_list(const RunOptions& o, const CampaignSpec& c, const StorePaths& paths,
                            const std::map<std::string, const RunSpec*>& spec_of, std::vector<std::string>* list) {
  if (o.task_runs.empty()) {
    std::vector<RunSpec> runs;
    std::set<std::string> seen;
    for (const auto& r : c.runs)
      if (seen.insert(r.id).second) runs.push_back(r);
    runs = schedule(std::move(runs), [&](const RunSpec& r) { return file_exists(paths.checkpoint(r.id)); });
    for (const auto& r : runs) list->push_back(r.id);
    return "";
  }
  std::string why;
  auto text = read_input_file(o.task_runs, kMaxInputBytes, &why);
  if (!text) return "the run list " + o.task_runs + " (--task-runs) " + why + "; resubmit with talus submit";
  int line = 0;
  for (const auto& l : lines_of(*text)) {
    ++line;
    std::string id = trim(l);
    if (id.empty() || id[0] == '#') continue;
    if (!spec_of.count(id))
      return o.task_runs + ":" + std::to_string(line) + ": run " + id + " is not a run of " + c.file +
             " (the campaign changed since talus submit?); resubmit with talus submit";
    list->push_back(id);
  }
  return "";
}

// "SLURM job J_T " (empty outside SLURM).
std::string slurm_job_words() {
  const char* aj = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* at = std::getenv("SLURM_ARRAY_TASK_ID");
  return aj && at ? std::string("SLURM job ") + aj + "_" + at + " " : std::string();
}

std::string host_name() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  return host;
}

// An array task: the store's lock held shared with the other tasks, each run's own lock held alone,
// no log and no store regenerated (the collate job does it).
class ArrayTask : public RunnerSteps {
 public:
  explicit ArrayTask(const RunOptions& o) : o_(o), job_(slurm_job_words()), host_(host_name()) {}

  int check_options() override {
    if (o_.store_given)
      if (std::string why = check_store_path(o_.store); !why.empty()) return refuse("--store " + o_.store + ": " + why);
    if (o_.tasks < 1 || o_.task < 0 || o_.task >= o_.tasks)
      return refuse("--task " + std::to_string(o_.task) + " --tasks " + std::to_string(o_.tasks) +
                    ": an array task needs 0 <= --task < --tasks (talus submit writes them: see "
                    "<store>.d/slurm/array.sh)");
    return kExitOk;
  }

  int jobs(const CampaignSpec&, int threads) const override {
    if (o_.jobs > 0) return o_.jobs;
    const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
    return cpus && std::atoi(cpus) > 0 ? std::max(1, std::atoi(cpus) / threads) : default_jobs(threads);
  }

  int open(const Runner& s) override {
    if (std::string why = check_store_owner(s.campaign, s.paths); !why.empty()) return refuse(why);
    for (const auto& r : s.campaign.runs) spec_of_.emplace(r.id, &r);
    if (std::string why = submission_list(o_, s.campaign, s.paths, spec_of_, &list_); !why.empty())
      return refuse(why);
    for (std::size_t i = 0; i < list_.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(o_.tasks)) == o_.task) mine_.push_back(list_[i]);
    return lock_store(s.paths);
  }

  int choose_runs(const Runner& s, Batch* batch) override {
    take_run_locks(s.paths, batch);
    batch->runs = queue_order(std::move(batch->runs), s.paths, s.jobs, s.campaign.order == "listed");
    batch->total = static_cast<int>(mine_.size());
    batch->before = already_ + elsewhere_;
    const CampaignSpec& c = s.campaign;
    std::printf("talus run %s --task %d --tasks %d (%son %s): campaign '%s' (%s), %zu runs in the list, %zu for this "
                "task: %d finished before, %d running elsewhere, %zu to run, %d job(s) x %d thread(s); run files in "
                "%s (the store is not regenerated here: talus collate %s)\n",
                c.file.c_str(), o_.task, o_.tasks, job_.c_str(), host_.c_str(), c.name.c_str(), c.hash.c_str(),
                list_.size(), mine_.size(), already_, elsewhere_, batch->runs.size(), s.jobs, s.threads,
                s.paths.runs.c_str(), s.paths.store.c_str());
    std::fflush(stdout);
    return kExitOk;
  }

  void say(const std::string& line) override { std::printf("%s\n", line.c_str()); }

  int close(const Runner& s, const Batch& batch, const QueueReport& rep) override {
    run_locks_.clear();
    if (rep.no_space) {
      error(no_space_message(rep.no_space->what()));
      return kExitNoSpace;
    }
    if (rep.no_memory) {
      error(no_memory_message(*rep.no_memory));
      return kExitNoMemory;
    }
    const bool stopped = stop_requested().load();
    int failed = 0, pending = 0;
    for (const auto& r : batch.runs) {
      std::string why;
      auto rec = try_read_run_file(s.paths.run_file(r.id), false, &why);
      if (!rec) ++pending;
      else if (rec->status == "failed") ++failed;
    }
    std::printf("%s: %d done, %d stable, %d failed; of the %zu runs of this task, %d failed and %d not finished%s\n",
                stopped ? "stopped" : "finished", rep.done, rep.stable, rep.failed, batch.runs.size(), failed, pending,
                stopped ? " (talus submit again runs them, from their checkpoints)" : "");
    return runner_exit_code(stopped, failed, pending);
  }

 private:
  // The store's lock, shared with the other tasks (a `talus run` or `talus collate` waits for them).
  int lock_store(const StorePaths& paths) {
    const std::string who = "talus run --task " + std::to_string(o_.task) + " --tasks " + std::to_string(o_.tasks) +
                            " (" + job_ + "pid " + std::to_string(::getpid()) + " on " + host_ + " since " +
                            now_utc() + ")\n";
    try {
      paths.create_dirs();
      make_dirs(locks_dir(paths));
      store_lock_.emplace(paths.lock, paths.dir, paths.store, who, 60.0);
    } catch (const LockBusy& e) {
      return refuse(e.what());
    } catch (const std::exception& e) {
      return refuse(std::string(e.what()) +
                    "; the array tasks write beside the store: give a store that every node can write");
    }
    return kExitOk;
  }

  // Takes each run's own lock; a run finished or held elsewhere is skipped.
  void take_run_locks(const StorePaths& paths, Batch* batch) {
    for (const auto& id : mine_) {
      if (is_finished(paths, id, o_.retry_failed)) {
        ++already_;
        continue;
      }
      std::unique_ptr<StoreLock> lock;
      try {
        lock = std::make_unique<StoreLock>(run_lock_path(paths, id), "run " + id);
      } catch (const LockBusy&) {
        ++elsewhere_;
        std::string h = lock_holder(run_lock_path(paths, id));
        std::printf("run %s: being run elsewhere (%s): skipped\n", id.c_str(), h.empty() ? "lock held" : h.c_str());
        continue;
      }
      if (is_finished(paths, id, o_.retry_failed)) {  // finished between the check and the lock
        ++already_;
        continue;
      }
      batch->runs.push_back(*spec_of_.at(id));
      run_locks_.push_back(std::move(lock));
    }
  }

  const RunOptions& o_;
  const std::string job_, host_;
  std::map<std::string, const RunSpec*> spec_of_;
  std::vector<std::string> list_, mine_;  // the submission's runs, and this task's share of them
  std::optional<SharedStoreLock> store_lock_;
  std::vector<std::unique_ptr<StoreLock>> run_locks_;
  int already_ = 0, elsewhere_ = 0;
};

}  // namespace

int run_array_task(const RunOptions& o) {
  ArrayTask steps(o);
  return run_campaign(o, steps);
}

// ---- talus submit -------------------------------------------------------------------------------
namespace {

// How each array task runs its share: threads per run, CPUs of the task, runs at once, runs in all.
struct TaskShape {
  int threads = 1, cpus = 1, jobs = 1, per_task = 1;
};

// The runs of the campaign not finished yet, and what the store holds of the others.
struct PendingRuns {
  std::vector<RunSpec> runs;     // in the campaign's order until scheduled
  std::size_t campaign_runs = 0;  // distinct runs of the campaign
  int failed_before = 0;          // finished runs that failed
};

// One submission: its number, its files in <store>.d/slurm/, and what its scripts say.
struct Submission {
  int number = 1;
  int runs = 0, tasks = 0;
  std::string store, sdir;  // the store (absolute) and its SLURM folder
  std::string campaign_copy, runs_file, array_sh, collate_sh;
  std::string array_arg;     // --array=0-(tasks-1)[%K]
  std::string command_line;  // the `talus submit` command the scripts quote
  std::string talus, cwd;    // the binary the jobs run, and where they start
};

// The campaign with --store in place; nothing after printing why.
std::optional<CampaignSpec> campaign_to_submit(const SubmitOptions& o) {
  auto c = load_campaign_or_report(o.campaign);
  if (!c || o.store.empty()) return c;
  if (std::string why = check_store_path(o.store); !why.empty()) {
    error("--store " + o.store + ": " + why);
    return std::nullopt;
  }
  c->store = o.store;
  return c;
}

// The tasks' shape from the options and the campaign: "" or why it cannot be.
std::string shape_tasks(const SubmitOptions& o, const CampaignSpec& c, TaskShape* shape) {
  shape->threads = o.threads > 0 ? o.threads : std::max(1, c.threads);
  shape->cpus = o.cpus_per_task > 0 ? o.cpus_per_task : shape->threads;
  if (shape->threads > shape->cpus)
    return "each run uses " + std::to_string(shape->threads) +
           " threads (the campaign's threads: or --threads), more than --cpus-per-task " + std::to_string(shape->cpus) +
           ": give --cpus-per-task " + std::to_string(shape->threads) + " or more, or fewer threads";
  shape->jobs = shape->cpus / shape->threads;
  shape->per_task = o.runs_per_task > 0 ? o.runs_per_task : shape->jobs;
  return "";
}

// "" or why sbatch would refuse the site's options or --time.
std::string check_sbatch_options(const SubmitOptions& o) {
  if (std::string why = check_site_options(o); !why.empty()) return why;
  if (!o.time.empty() && !valid_slurm_time(o.time))
    return "--time " + shell_quote(o.time) + ": not a SLURM time limit; write HH:MM:SS (e.g. --time 12:00:00) or D-HH:MM:SS";
  return "";
}

std::string no_sbatch_message(const SubmitOptions& o, const CampaignSpec& c) {
  return "sbatch is not on PATH: talus submit needs SLURM (on a cluster: `module load slurm` or ask its admins; on "
         "Debian: apt-get install slurm-wlm). To run the campaign on this machine instead: talus run " + c.file +
         (o.store.empty() ? "" : " --store " + o.store) + " (talus submit --dry-run writes the job scripts anyway)";
}

// The partitions sinfo lists, as "a, b" ("" without sinfo).
std::string known_partitions(const std::string& sinfo) {
  if (sinfo.empty()) return "";
  std::set<std::string> names;
  for (const auto& l : lines_of(run_command({sinfo, "-h", "-o", "%R"}).out))
    if (!trim(l).empty()) names.insert(trim(l));
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  return known;
}

// What SLURM says of a partition: missing, or not reachable (with its words).
struct PartitionAnswer {
  bool missing = false, unreachable = false;
  std::string said;
};
PartitionAnswer ask_for_partition(const std::string& partition, const std::string& scontrol,
                                  const std::string& sinfo) {
  PartitionAnswer a;
  if (!scontrol.empty()) {
    auto r = run_command({scontrol, "show", "partition", partition});
    a.said = first_line(r.err.empty() ? r.out : r.err);
    a.missing = r.status != 0 && a.said.find("not found") != std::string::npos;
    a.unreachable = r.status != 0 && !a.missing;
  } else if (!sinfo.empty()) {
    auto r = run_command({sinfo, "-h", "-p", partition});
    a.said = first_line(r.err);
    a.unreachable = r.status != 0;
    a.missing = !a.unreachable && trim(r.out).empty();
  }
  return a;
}

// "" when --partition is absent or on the cluster, else why it is refused. One that cannot be checked
// is refused, but only warned of in a dry run.
std::string check_partition(const SubmitOptions& o) {
  if (o.partition.empty()) return "";
  // A partition name is letters, digits, '_', '-' and '.' (a comma between names): it reaches
  // the job scripts' #SBATCH lines and the command they quote, so nothing else is let through.
  static const std::regex name(R"(^[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*$)");
  if (!std::regex_match(o.partition, name))
    return "--partition " + shell_quote(o.partition) +
           ": not a partition name (letters, digits, '_', '-' and '.', names separated by commas); sinfo -s lists "
           "the partitions";
  const std::string scontrol = find_in_path("scontrol"), sinfo = find_in_path("sinfo");
  const std::string known = known_partitions(sinfo);
  const PartitionAnswer a = ask_for_partition(o.partition, scontrol, sinfo);
  if (a.missing)
    return "--partition " + shell_quote(o.partition) + ": no such partition on this cluster" +
           (a.said.empty() ? std::string() : " (" + a.said + ")") +
           (known.empty() ? std::string("; sinfo -s lists the partitions")
                          : "; the partitions are: " + known + " (sinfo -s)");
  if (a.unreachable) {
    std::string m = "cannot check --partition " + shell_quote(o.partition) + " with SLURM (" + a.said +
                    "); is slurmctld up and SLURM_CONF right? (scontrol ping)";
    if (!o.dry_run) return m;
    std::printf("warning: %s\n", m.c_str());
  }
  return "";
}

// Makes the store's folders with the SLURM side (the tasks write there, the collate job too) and
// checks that it can be written: "" or why not.
std::string make_slurm_folders(const StorePaths& paths, const std::string& store) {
  const std::string sdir = slurm_dir(paths);
  try {
    paths.create_dirs();
    make_dirs(sdir + "/logs");
    make_dirs(locks_dir(paths));
    const std::string probe = sdir + "/.write-test";
    write_file_atomic(probe, "talus submit\n");
    remove_file(probe);
  } catch (const std::exception& e) {
    return std::string("the store ") + store + " cannot be written: " + e.what() +
           "; the array tasks write their runs beside it: give --store PATH on a filesystem every node can write "
           "(e.g. your home or project directory)";
  }
  return "";
}

void warn_if_node_local(const std::string& store) {
  for (const char* local : {"/tmp/", "/var/tmp/", "/dev/shm/"})
    if (store.rfind(local, 0) == 0)
      std::printf("warning: the store %s is under %s, which compute nodes do not usually share: fine on one machine, "
                  "not on a cluster\n", store.c_str(), local);
}

// "" or why the store cannot be submitted now: a `talus run` or `talus collate` holds it.
std::string store_in_use(const StorePaths& paths, const std::string& store) {
  if (!lock_is_held(paths.lock, paths.dir)) return "";
  std::string h = lock_holder(paths.lock);
  return "store " + store + " is in use by a `talus run` or `talus collate`" + (h.empty() ? "" : " (" + h + ")") +
         "; wait for it to finish or stop it (Ctrl-C), then submit";
}

PendingRuns runs_to_submit(const CampaignSpec& c, const StorePaths& paths) {
  auto finished = finished_runs(paths);
  PendingRuns p;
  std::set<std::string> ids;
  for (const auto& r : c.runs) {
    if (!ids.insert(r.id).second) continue;
    auto it = finished.find(r.id);
    if (it == finished.end()) p.runs.push_back(r);
    else if (it->second == "failed") ++p.failed_before;
  }
  p.campaign_runs = ids.size();
  return p;
}

// Keeps the campaign text beside the store (what talus collate reads), saying how it differs from the last.
void keep_campaign_text(const StorePaths& paths, const CampaignSpec& c) {
  const CampaignChange change = note_campaign_change(paths, c);  // (reads the text it replaces)
  write_file_atomic(paths.campaign, c.text);
  if (!change.changed) return;
  std::printf("the campaign text differs from the one this store was last run with (kept as %s):\n",
              change.earlier_copy.c_str());
  for (const auto& l : change.lines) std::printf("  %s\n", l.c_str());
}

// The `talus submit` command line the scripts quote: running it again runs what is left.
std::string submit_command_line(const SubmitOptions& o, const CampaignSpec& c) {
  std::string line = "talus submit " + shell_quote(c.file);
  if (!o.store.empty()) line += " --store " + shell_quote(o.store);
  if (!o.partition.empty()) line += " --partition " + shell_quote(o.partition);
  if (!o.time.empty()) line += " --time " + shell_quote(o.time);
  if (o.cpus_per_task > 0) line += " --cpus-per-task " + std::to_string(o.cpus_per_task);
  if (o.threads > 0) line += " --threads " + std::to_string(o.threads);
  if (o.runs_per_task > 0) line += " --runs-per-task " + std::to_string(o.runs_per_task);
  if (o.max_parallel > 0) line += " --max-parallel " + std::to_string(o.max_parallel);
  for (const auto& l : o.setup) line += " --setup " + shell_quote(l);
  return line + site_options_text(o);
}

Submission next_submission(const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths,
                           const std::string& store, int runs, int per_task) {
  Submission s;
  for (const auto& j : read_jobs(paths)) s.number = std::max(s.number, j.submission + 1);
  s.runs = runs;
  s.tasks = (runs + per_task - 1) / per_task;
  s.store = store;
  s.sdir = slurm_dir(paths);
  const std::string sub = std::to_string(s.number);
  s.campaign_copy = s.sdir + "/campaign-" + sub + ".yaml";
  s.runs_file = s.sdir + "/runs-" + sub + ".txt";
  s.array_sh = s.sdir + "/array.sh";
  s.collate_sh = s.sdir + "/collate.sh";
  s.talus = self_executable();
  s.cwd = fs::current_path().string();
  s.array_arg =
      "--array=0-" + std::to_string(s.tasks - 1) + (o.max_parallel > 0 ? "%" + std::to_string(o.max_parallel) : "");
  s.command_line = submit_command_line(o, c);
  return s;
}

// Talus's #SBATCH lines of a job, then the site's (a later line overrides an earlier one).
std::string sbatch_header(const SubmitOptions& o, const std::string& job_name, const std::string& output,
                          int job_cpus) {
  std::string h;
  h += "#SBATCH --job-name=" + job_name + "\n";
  h += "#SBATCH --cpus-per-task=" + std::to_string(job_cpus) + "\n";
  if (!o.partition.empty()) h += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) h += "#SBATCH --time=" + o.time + "\n";
  h += "#SBATCH --output=" + output + "\n";
  h += "#SBATCH --open-mode=append\n";
  return h + site_sbatch_lines(o);
}

// The set-up lines run first, before `set -u` (module and conda scripts read unset variables) and
// before any work; `set -e` stops the job at a set-up line that fails, with its message in the log.
std::string setup_lines(const SubmitOptions& o, const Submission& s) {
  std::string lines = "set -e\ncd " + shell_quote(s.cwd) + "\n";
  for (const auto& l : o.setup) lines += l + "\n";
  return lines;
}

// The first lines of both scripts: who wrote them, when, for which campaign and store. Every text
// from outside (the command line, paths) goes through shell_quote, so it stays on its comment line.
std::string script_origin(const Submission& s, const CampaignSpec& c) {
  return "#!/bin/bash\n# Written by `" + s.command_line + "` on " + now_utc() + " (submission " +
         std::to_string(s.number) + ")\n# campaign " + shell_quote(c.name) + " (" + c.hash + "), store " +
         shell_quote(s.store) + "\n";
}

// What an array task does, in the words of the array script's header.
std::string array_description(const Submission& s, const StorePaths& paths, const TaskShape& shape,
                              std::size_t campaign_runs) {
  const std::string tasks = std::to_string(s.tasks);
  return "# " + std::to_string(s.runs) + " of the " + std::to_string(campaign_runs) +
         " runs were not finished at submission; they are listed, in queue order, in\n"
         "#   " + shell_quote(s.runs_file) + "\n"
         "# Array task I (of " + tasks + ") runs the lines i with i mod " + tasks + " = I, " +
         std::to_string(shape.jobs) + " at once with " + std::to_string(shape.threads) + " thread(s) each.\n"
         "# A run already finished (by another task, or by a local `talus run`) is skipped, a run held by\n"
         "# another task (<store>.d/locks/<run_id>.lock) is skipped, a run with a checkpoint resumes from it.\n"
         "# Each finished run is written atomically to " + shell_quote(paths.runs + "/") + "<run_id>.h5; the collate job\n"
         "# (collate.sh, --dependency=afterany) then rebuilds the store. Stopped by scancel or the time\n"
         "# limit (SIGTERM), a task checkpoints its runs; `" + s.command_line + "` again runs what is left.\n";
}

std::string array_script(const Submission& s, const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths,
                         const TaskShape& shape, std::size_t campaign_runs) {
  std::string t = script_origin(s, c) + array_description(s, paths, shape, campaign_runs);
  t += "# Submitted as: sbatch " + s.array_arg + " " + shell_quote(s.array_sh) + "\n";
  t += sbatch_header(o, "talus-" + c.name, s.sdir + "/logs/array-%A_%a.out", shape.cpus);
  t += setup_lines(o, s) + "set -u\n";
  t += "export OMP_NUM_THREADS=" + std::to_string(shape.threads) + "\n";
  t += "exec " + shell_quote(s.talus) + " run " + shell_quote(s.campaign_copy) + " --store " + shell_quote(s.store) +
       " --task \"$SLURM_ARRAY_TASK_ID\" --tasks " + std::to_string(s.tasks) + " --task-runs " +
       shell_quote(s.runs_file) + " --jobs " + std::to_string(shape.jobs) + " --threads " +
       std::to_string(shape.threads) + "\n";
  return t;
}

std::string collate_script(const Submission& s, const SubmitOptions& o, const CampaignSpec& c,
                           const StorePaths& paths) {
  std::string t = script_origin(s, c);
  t += "# Runs after the array job(s) of the store end in any way (--dependency=afterany): rebuilds the\n"
       "# store from " + shell_quote(paths.runs + "/") + "*.h5 and shows what is finished.\n";
  t += "# Submitted as: sbatch --dependency=afterany:<array job id> " + shell_quote(s.collate_sh) + "\n";
  t += sbatch_header(o, "talus-" + c.name + "-collate", s.sdir + "/logs/collate-%j.out", 1);
  t += setup_lines(o, s) + "set +e -u\n";
  t += shell_quote(s.talus) + " collate " + shell_quote(s.store) + "\nrc=$?\n";
  t += shell_quote(s.talus) + " status " + shell_quote(s.store) + "\nexit $rc\n";
  return t;
}

// Writes the submission's campaign copy, its run list and the two job scripts: "" or why not.
std::string write_submission(const Submission& s, const CampaignSpec& c, const std::vector<RunSpec>& runs,
                             const std::string& array_text, const std::string& collate_text) {
  std::string list;
  for (const auto& r : runs) list += r.id + "\n";
  try {
    write_file_atomic(s.campaign_copy, c.text);
    write_file_atomic(s.runs_file, list);
    write_file_atomic(s.array_sh, array_text);
    write_file_atomic(s.collate_sh, collate_text);
    ::chmod(s.array_sh.c_str(), 0755);
    ::chmod(s.collate_sh.c_str(), 0755);
  } catch (const std::exception& e) {
    return std::string("cannot write the job scripts: ") + e.what();
  }
  return "";
}

void print_submission(const Submission& s, const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths,
                      const TaskShape& shape, const PendingRuns& pending) {
  std::vector<std::string> ids;
  for (const auto& r : pending.runs) ids.push_back(r.id);
  const std::size_t busy = runs_running_in_tasks(paths, ids).size();
  std::printf("talus submit %s: campaign '%s' (%s), %zu runs: %zu finished, %d to run in %d array task(s) of up to "
              "%d run(s), %d at once x %d thread(s) per task%s\n",
              shell_quote(c.file).c_str(), c.name.c_str(), c.hash.c_str(), pending.campaign_runs,
              pending.campaign_runs - s.runs,
              s.runs, s.tasks, shape.per_task, shape.jobs, shape.threads,
              o.max_parallel > 0 ? (", at most " + std::to_string(o.max_parallel) + " task(s) at once").c_str() : "");
  if (busy > 0)
    std::printf("%zu of them are running in tasks of an earlier submission now: the new tasks skip them while they "
                "run, and run them if they stop unfinished\n", busy);
  std::printf("job scripts: %s, %s\n", shell_quote(s.array_sh).c_str(), shell_quote(s.collate_sh).c_str());
}

// The jobs of earlier submissions still in the queue: arrays queued or running (the new collate job
// waits for them), and collate jobs still pending (cancelled: the new one collates everything).
struct EarlierJobs {
  std::vector<std::string> active_arrays, pending_collates;
};
EarlierJobs earlier_jobs(const StorePaths& paths) {
  EarlierJobs e;
  const std::string squeue = find_in_path("squeue");
  if (squeue.empty()) return e;
  for (const auto& j : read_jobs(paths)) {
    auto states = squeue_states(squeue, j.id, nullptr);
    if (!states || states->empty()) continue;
    if (j.kind == "array") e.active_arrays.push_back(j.id);
    else if (std::all_of(states->begin(), states->end(), [](const std::string& s) { return s == "PENDING"; }))
      e.pending_collates.push_back(j.id);
  }
  return e;
}

// sbatch --parsable ARGS: the job id, or false after printing sbatch's refusal.
bool sbatch_job(const std::string& sbatch, const std::vector<std::string>& args, std::string* jobid) {
  std::vector<std::string> argv = {sbatch, "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  auto r = run_command(argv);
  std::string out = first_line(r.out);
  *jobid = out.substr(0, out.find(';'));
  if (r.status == 0 && !jobid->empty() && jobid->find_first_not_of("0123456789") == std::string::npos) return true;
  std::string cmd;
  for (const auto& a : argv) {
    if (!cmd.empty()) cmd += ' ';
    cmd += shell_quote(a);
  }
  if (r.timed_out)
    error(r.err + "; the job may be queued all the same: look with squeue --me before you submit again (command: " +
          cmd + ")");
  else
    error("sbatch refused the job: " + trim(r.err.empty() ? r.out : r.err) + " (command: " + cmd + ")");
  return false;
}

// Submits the array job, then the collate job after it and after the earlier arrays still queued.
int submit_jobs(const Submission& s, const StorePaths& paths, const std::string& sbatch) {
  const EarlierJobs earlier = earlier_jobs(paths);
  std::string array_id, collate_id;
  if (!sbatch_job(sbatch, {s.array_arg, s.array_sh}, &array_id)) return kExitInput;
  append_job(paths, array_id, "array", s.number, std::to_string(s.tasks));
  const std::string scancel = find_in_path("scancel");
  for (const auto& id : earlier.pending_collates) {
    if (!scancel.empty()) run_command({scancel, id});
    std::printf("cancelled the pending collate job %s of an earlier submission (the new one collates everything)\n",
                id.c_str());
  }
  std::string after = array_id;
  for (const auto& id : earlier.active_arrays) after += ":" + id;
  if (!sbatch_job(sbatch, {"--dependency=afterany:" + after, s.collate_sh}, &collate_id)) {
    error("the array job " + array_id + " is submitted; collate by hand when it ends: talus collate " + s.store);
    return kExitInput;
  }
  append_job(paths, collate_id, "collate", s.number, "-");
  std::printf("submitted array job %s (%d task(s)) and collate job %s (after %s)\n", array_id.c_str(), s.tasks,
              collate_id.c_str(), after.c_str());
  std::printf("follow: talus status %s   (squeue -j %s,%s; logs in %s/logs/)\n", s.store.c_str(), array_id.c_str(),
              collate_id.c_str(), s.sdir.c_str());
  return kExitOk;
}

// "" or why a text that reaches the job scripts as is cannot: the --setup lines (shell lines by
// design, but one line each), and the paths the scripts and sbatch read unquoted (#SBATCH --output
// under the store's folder). Every other value is quoted (shell_quote) or checked with its option.
std::string check_script_text(const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths) {
  for (const auto& l : o.setup)
    if (std::string b = control_byte_in(l); !b.empty())
      return "--setup " + shell_quote(l) + ": holds " + b +
             "; one shell line each (repeat --setup for more lines, or put them in a script and --setup 'source FILE')";
  if (std::string b = control_byte_in(paths.store); !b.empty()) {
    const std::string from = !control_byte_in(c.store).empty()
                                 ? (o.store.empty() ? "store: " + shell_quote(c.store) + " of " + shell_quote(c.file)
                                                    : "--store " + shell_quote(c.store))
                                 : "the working folder " + shell_quote(fs::current_path().string());
    return from + ": the store's path " + shell_quote(paths.store) + " holds " + b +
           ", which a SLURM job script cannot hold (#SBATCH --output names its folder); give --store a path without it";
  }
  // sbatch splits a #SBATCH line at blanks (and reads quotes, backslashes and % patterns in --output): the
  // logs' path, under the store's folder, must be one plain word.
  if (const auto at = paths.store.find_first_of(" \t\"'\\%"); at != std::string::npos)
    return "the store's path " + shell_quote(paths.store) + " holds " +
           (paths.store[at] == ' ' ? std::string("a blank") : "'" + std::string(1, paths.store[at]) + "'") +
           ", which the job scripts' #SBATCH --output line cannot hold (sbatch splits it at blanks and reads "
           "quotes and % patterns); give --store a path without blanks, quotes, backslashes or %";
  return "";
}

// The checks of `talus submit` before anything is written: "" or the message of the refusal.
std::string check_submission(const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths,
                             TaskShape* shape) {
  if (std::string why = shape_tasks(o, c, shape); !why.empty()) return why;
  if (std::string why = check_sbatch_options(o); !why.empty()) return why;
  if (std::string why = check_script_text(o, c, paths); !why.empty()) return why;
  if (std::string why = check_store_owner(c, paths); !why.empty()) return why;
  if (find_in_path("sbatch").empty() && !o.dry_run) return no_sbatch_message(o, c);
  return check_partition(o);
}

}  // namespace

namespace {
// The submission's list order (see cmd_submit): as many list-schedule workers as the array runs at once.
std::vector<RunSpec> submission_order(std::vector<RunSpec> runs, const CampaignSpec& c, const StorePaths& paths,
                                      const SubmitOptions& o, const TaskShape& shape) {
  if (c.order == "listed")
    return schedule(std::move(runs), [&](const RunSpec& r) { return file_exists(paths.checkpoint(r.id)); });
  const int n = static_cast<int>(runs.size());
  const int tasks = (n + shape.per_task - 1) / shape.per_task;
  const int at_once = o.max_parallel > 0 ? std::min(tasks, o.max_parallel) : tasks;
  return queue_order(std::move(runs), paths, std::max(1, at_once * shape.jobs), false);
}
}  // namespace

int cmd_submit(const SubmitOptions& o) {
  auto c = campaign_to_submit(o);
  if (!c) return kExitInput;
  const std::string store = absolute_path(c->store);
  const StorePaths paths = StorePaths::of(store);
  TaskShape shape;
  if (std::string why = check_submission(o, *c, paths, &shape); !why.empty()) return refuse(why);
  if (std::string why = make_slurm_folders(paths, store); !why.empty()) return refuse(why);
  warn_if_node_local(store);
  if (std::string why = store_in_use(paths, store); !why.empty()) return refuse(why);
  {  // a store without its run files (copied without x.d/): its runs are written back, not submitted again
    std::string note;
    const auto restored = restore_run_files(paths, c->name, &note);
    if (!restored.empty())
      std::printf("restored %zu run file(s) from the store into %s (their runs are finished)\n", restored.size(),
                  shell_quote(paths.runs).c_str());
    if (!note.empty()) std::printf("warning: %s\n", note.c_str());
  }

  PendingRuns pending = runs_to_submit(*c, paths);
  keep_campaign_text(paths, *c);
  if (pending.runs.empty()) {
    std::printf("campaign '%s': all %zu runs are finished (%d failed); nothing to submit. Collate: talus collate %s\n",
                c->name.c_str(), pending.campaign_runs, pending.failed_before, store.c_str());
    return kExitOk;
  }
  // Queue order: checkpointed runs first, then longest expected first, as a list schedule on the workers
  // that run at once (the first tasks of the array take the first entries: task t runs entries t, t + M, ...),
  // or the campaign's order with `order: listed` (one run of each column first, as the tasks all start).
  pending.runs = submission_order(std::move(pending.runs), *c, paths, o, shape);
  const Submission s =
      next_submission(o, *c, paths, store, static_cast<int>(pending.runs.size()), shape.per_task);
  const std::string array_text = array_script(s, o, *c, paths, shape, pending.campaign_runs);
  const std::string collate_text = collate_script(s, o, *c, paths);
  if (std::string why = write_submission(s, *c, pending.runs, array_text, collate_text); !why.empty())
    return refuse(why);
  print_submission(s, o, *c, paths, shape, pending);
  if (o.dry_run) {
    std::printf("dry run: would submit\n  sbatch --parsable %s %s\n  sbatch --parsable "
                "--dependency=afterany:<array job id> %s\n",
                s.array_arg.c_str(), s.array_sh.c_str(), s.collate_sh.c_str());
    return kExitOk;
  }
  return submit_jobs(s, paths, find_in_path("sbatch"));
}

}  // namespace talus
