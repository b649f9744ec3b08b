#include "study/cluster/slurm_store.hpp"

#include <sstream>

#include "study/cluster/slurm_commands.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/text.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"

namespace talus {

std::string slurm_dir(const StorePaths& p) { return p.dir + "/slurm"; }
std::string locks_dir(const StorePaths& p) { return p.dir + "/locks"; }
std::string jobs_file(const StorePaths& p) { return slurm_dir(p) + "/jobs.txt"; }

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
std::map<std::string, RunStatus> finished_runs(const StorePaths& paths) {
  std::map<std::string, RunStatus> status;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string why;
    if (auto rec = try_read_run_file(paths.runs + "/" + name, false, &why)) status[rec->run_id] = rec->status;
  }
  return status;
}

bool is_finished(const StorePaths& paths, const std::string& id, bool retry_failed) {
  std::string why;
  auto rec = try_read_run_file(paths.run_file(id), false, &why);
  return rec && !(retry_failed && rec->status == RunStatus::failed);
}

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

void print_slurm_status(const StorePaths& paths, const Console& io) {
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
      std::fprintf(io.out, "slurm: squeue -j %s failed: %s\n", j.id.c_str(), why.c_str());
      return;
    }
    if (states->empty()) continue;
    ++active;
    std::map<std::string, int> count;
    for (const auto& s : *states) ++count[s];
    std::string text;
    for (const auto& [state, n] : count) text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + state;
    std::fprintf(io.out, "slurm: %s job %s (submission %d): %s\n", j.kind.c_str(), j.id.c_str(), j.submission,
                j.kind == "array" ? (text + " task(s)").c_str() : text.c_str());
  }
  if (active == 0)
    std::fprintf(io.out, "slurm: none of the %zu job(s) of %s is queued or running\n", seen.size(), jobs_file(paths).c_str());
}

}  // namespace talus
