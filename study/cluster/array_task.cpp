#include "study/cluster/array_task.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "study/campaign/run_limits.hpp"
#include "study/cluster/slurm_store.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/text.hpp"
#include "study/queue/queue.hpp"
#include "study/queue/stop_signals.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"
#include "study/store/store_owner.hpp"

namespace talus {

namespace {

// The store's lock held shared by an array task: `talus run` and `talus collate` (exclusive) wait
// for the tasks, the tasks wait (up to `wait_s`) for them.
class SharedStoreLock {
 public:
  SharedStoreLock(const std::string& lock_path, const std::string& folder, const std::string& store,
                  const std::string& who, double wait_s, std::FILE* out) {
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
        std::fprintf(out, "waiting for the store's lock, held by %s\n", holder.empty() ? "another process" : holder.c_str());
        std::fflush(out);
        told = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    // The store's folder too, shared (study/store/lock.hpp): a local runner whose lock file was removed still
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

}  // namespace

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
  ArrayTask(const RunOptions& o, const Console& io) : o_(o), io_(io), job_(slurm_job_words()), host_(host_name()) {}

  Ending check_options() override {
    if (o_.store_given)
      if (std::string why = check_store_path(o_.store); !why.empty()) return refuse(io_, "--store " + o_.store + ": " + why);
    if (o_.tasks < 1 || o_.task < 0 || o_.task >= o_.tasks)
      return refuse(io_, "--task " + std::to_string(o_.task) + " --tasks " + std::to_string(o_.tasks) +
                    ": an array task needs 0 <= --task < --tasks (talus submit writes them: see "
                    "<store>.d/slurm/array.sh)");
    return Ending::ok;
  }

  int jobs(const CampaignSpec&, int threads) const override {
    if (o_.jobs > 0) return o_.jobs;
    const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
    return cpus && std::atoi(cpus) > 0 ? std::max(1, std::atoi(cpus) / threads) : default_jobs(threads);
  }

  Ending open(const Runner& s) override {
    if (std::string why = check_store_owner(s.campaign, s.paths); !why.empty()) return refuse(io_, why);
    for (const auto& r : s.campaign.runs) spec_of_.emplace(r.id, &r);
    if (std::string why = submission_list(o_, s.campaign, s.paths, spec_of_, &list_); !why.empty())
      return refuse(io_, why);
    for (std::size_t i = 0; i < list_.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(o_.tasks)) == o_.task) mine_.push_back(list_[i]);
    return lock_store(s.paths);
  }

  Ending choose_runs(const Runner& s, Batch* batch) override {
    take_run_locks(s.paths, batch);
    batch->runs = queue_order(std::move(batch->runs), s.paths, s.jobs, s.campaign.order == "listed");
    batch->total = static_cast<int>(mine_.size());
    batch->before = already_ + elsewhere_;
    const CampaignSpec& c = s.campaign;
    std::fprintf(io_.out, "talus run %s --task %d --tasks %d (%son %s): campaign '%s' (%s), %zu runs in the list, %zu for this "
                "task: %d finished before, %d running elsewhere, %zu to run, %d job(s) x %d thread(s); run files in "
                "%s (the store is not regenerated here: talus collate %s)\n",
                c.file.c_str(), o_.task, o_.tasks, job_.c_str(), host_.c_str(), c.name.c_str(), c.hash.c_str(),
                list_.size(), mine_.size(), already_, elsewhere_, batch->runs.size(), s.jobs, s.threads,
                s.paths.runs.c_str(), s.paths.store.c_str());
    std::fflush(io_.out);
    return Ending::ok;
  }

  void say(const std::string& line) override { std::fprintf(io_.out, "%s\n", line.c_str()); }

  Ending close(const Runner& s, const Batch& batch, const QueueReport& rep) override {
    run_locks_.clear();
    if (rep.no_space) {
      say_error(io_, no_space_message(rep.no_space->what()));
      return Ending::no_space;
    }
    if (rep.no_memory) {
      say_error(io_, no_memory_message(*rep.no_memory));
      return Ending::no_memory;
    }
    const bool stopped = stop_requested().load();
    int failed = 0, pending = 0;
    for (const auto& r : batch.runs) {
      std::string why;
      auto rec = try_read_run_file(s.paths.run_file(r.id), false, &why);
      if (!rec) ++pending;
      else if (rec->status == RunStatus::failed) ++failed;
    }
    std::fprintf(io_.out, "%s: %d done, %d stable, %d failed; of the %zu runs of this task, %d failed and %d not finished%s\n",
                stopped ? "stopped" : "finished", rep.done, rep.stable, rep.failed, batch.runs.size(), failed, pending,
                stopped ? " (talus submit again runs them, from their checkpoints)" : "");
    return runner_ending(stopped, failed, pending);
  }

 private:
  // The store's lock, shared with the other tasks (a `talus run` or `talus collate` waits for them).
  Ending lock_store(const StorePaths& paths) {
    const std::string who = "talus run --task " + std::to_string(o_.task) + " --tasks " + std::to_string(o_.tasks) +
                            " (" + job_ + "pid " + std::to_string(::getpid()) + " on " + host_ + " since " +
                            now_utc() + ")\n";
    try {
      paths.create_dirs();
      make_dirs(locks_dir(paths));
      store_lock_.emplace(paths.lock, paths.dir, paths.store, who, 60.0, io_.out);
    } catch (const LockBusy& e) {
      return refuse(io_, e.what());
    } catch (const std::exception& e) {
      return refuse(io_, std::string(e.what()) +
                    "; the array tasks write beside the store: give a store that every node can write");
    }
    return Ending::ok;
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
        std::fprintf(io_.out, "run %s: being run elsewhere (%s): skipped\n", id.c_str(), h.empty() ? "lock held" : h.c_str());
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
  const Console io_;
  const std::string job_, host_;
  std::map<std::string, const RunSpec*> spec_of_;
  std::vector<std::string> list_, mine_;  // the submission's runs, and this task's share of them
  std::optional<SharedStoreLock> store_lock_;
  std::vector<std::unique_ptr<StoreLock>> run_locks_;
  int already_ = 0, elsewhere_ = 0;
};

}  // namespace

Ending run_array_task(const RunOptions& o, const Console& io, StatusOutput& status) {
  ArrayTask steps(o, io);
  return run_campaign(o, steps, io, status);
}

}  // namespace talus
