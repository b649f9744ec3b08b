#include "study/cluster/submission.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <regex>
#include <set>

#include "study/cluster/slurm_commands.hpp"
#include "study/cluster/slurm_store.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/text.hpp"
#include "study/queue/queue.hpp"
#include "study/store/campaign_change.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"
#include "study/store/store_owner.hpp"

namespace fs = std::filesystem;

namespace talus {

namespace {

// HH:MM:SS and the other forms sbatch --time takes: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S.
bool valid_slurm_time(const std::string& t) {
  static const std::regex re(R"(^(\d+|\d+:\d{1,2}|\d+:\d{1,2}:\d{1,2}|\d+-\d+|\d+-\d+:\d{1,2}|\d+-\d+:\d{1,2}:\d{1,2}|UNLIMITED|unlimited|infinite)$)");
  return std::regex_match(t, re);
}

}  // namespace

namespace {

// The runs of the campaign not finished yet, and what the store holds of the others.
struct PendingRuns {
  std::vector<RunSpec> runs;     // in the campaign's order until scheduled
  std::size_t campaign_runs = 0;  // distinct runs of the campaign
  int failed_before = 0;          // finished runs that failed
};

// The campaign with --store in place; nothing after printing why.
std::optional<CampaignSpec> campaign_to_submit(const SubmitOptions& o, const Console& io) {
  auto c = load_campaign_or_report(o.campaign, io);
  if (!c || o.store.empty()) return c;
  if (std::string why = check_store_path(o.store); !why.empty()) {
    say_error(io, "--store " + o.store + ": " + why);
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
std::string check_partition(const SubmitOptions& o, const Console& io) {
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
    std::fprintf(io.out, "warning: %s\n", m.c_str());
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

void warn_if_node_local(const std::string& store, const Console& io) {
  for (const char* local : {"/tmp/", "/var/tmp/", "/dev/shm/"})
    if (store.rfind(local, 0) == 0)
      std::fprintf(io.out, "warning: the store %s is under %s, which compute nodes do not usually share: fine on one machine, "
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
    else if (it->second == RunStatus::failed) ++p.failed_before;
  }
  p.campaign_runs = ids.size();
  return p;
}

// Keeps the campaign text beside the store (what talus collate reads), saying how it differs from the last.
void keep_campaign_text(const StorePaths& paths, const CampaignSpec& c, const Console& io) {
  const CampaignChange change = note_campaign_change(paths, c);  // (reads the text it replaces)
  write_file_atomic(paths.campaign, c.text);
  if (!change.changed) return;
  std::fprintf(io.out, "the campaign text differs from the one this store was last run with (kept as %s):\n",
              change.earlier_copy.c_str());
  for (const auto& l : change.lines) std::fprintf(io.out, "  %s\n", l.c_str());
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
                      const TaskShape& shape, const PendingRuns& pending, const Console& io) {
  std::vector<std::string> ids;
  for (const auto& r : pending.runs) ids.push_back(r.id);
  const std::size_t busy = runs_running_in_tasks(paths, ids).size();
  std::fprintf(io.out, "talus submit %s: campaign '%s' (%s), %zu runs: %zu finished, %d to run in %d array task(s) of up to "
              "%d run(s), %d at once x %d thread(s) per task%s\n",
              shell_quote(c.file).c_str(), c.name.c_str(), c.hash.c_str(), pending.campaign_runs,
              pending.campaign_runs - s.runs,
              s.runs, s.tasks, shape.per_task, shape.jobs, shape.threads,
              o.max_parallel > 0 ? (", at most " + std::to_string(o.max_parallel) + " task(s) at once").c_str() : "");
  if (busy > 0)
    std::fprintf(io.out, "%zu of them are running in tasks of an earlier submission now: the new tasks skip them while they "
                "run, and run them if they stop unfinished\n", busy);
  std::fprintf(io.out, "job scripts: %s, %s\n", shell_quote(s.array_sh).c_str(), shell_quote(s.collate_sh).c_str());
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
bool sbatch_job(const std::string& sbatch, const std::vector<std::string>& args, std::string* jobid,
                const Console& io) {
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
    say_error(io, r.err + "; the job may be queued all the same: look with squeue --me before you submit again (command: " +
          cmd + ")");
  else
    say_error(io, "sbatch refused the job: " + trim(r.err.empty() ? r.out : r.err) + " (command: " + cmd + ")");
  return false;
}

// Submits the array job, then the collate job after it and after the earlier arrays still queued.
Ending submit_jobs(const Submission& s, const StorePaths& paths, const std::string& sbatch, const Console& io) {
  const EarlierJobs earlier = earlier_jobs(paths);
  std::string array_id, collate_id;
  if (!sbatch_job(sbatch, {s.array_arg, s.array_sh}, &array_id, io)) return Ending::bad_input;
  append_job(paths, array_id, "array", s.number, std::to_string(s.tasks));
  const std::string scancel = find_in_path("scancel");
  for (const auto& id : earlier.pending_collates) {
    if (!scancel.empty()) run_command({scancel, id});
    std::fprintf(io.out, "cancelled the pending collate job %s of an earlier submission (the new one collates everything)\n",
                id.c_str());
  }
  std::string after = array_id;
  for (const auto& id : earlier.active_arrays) after += ":" + id;
  if (!sbatch_job(sbatch, {"--dependency=afterany:" + after, s.collate_sh}, &collate_id, io)) {
    say_error(io, "the array job " + array_id + " is submitted; collate by hand when it ends: talus collate " + s.store);
    return Ending::bad_input;
  }
  append_job(paths, collate_id, "collate", s.number, "-");
  std::fprintf(io.out, "submitted array job %s (%d task(s)) and collate job %s (after %s)\n", array_id.c_str(), s.tasks,
              collate_id.c_str(), after.c_str());
  std::fprintf(io.out, "follow: talus status %s   (squeue -j %s,%s; logs in %s/logs/)\n", s.store.c_str(), array_id.c_str(),
              collate_id.c_str(), s.sdir.c_str());
  return Ending::ok;
}

// The checks of `talus submit` before anything is written: "" or the message of the refusal.
std::string check_submission(const SubmitOptions& o, const CampaignSpec& c, const StorePaths& paths,
                             TaskShape* shape, const Console& io) {
  if (std::string why = shape_tasks(o, c, shape); !why.empty()) return why;
  if (std::string why = check_sbatch_options(o); !why.empty()) return why;
  if (std::string why = check_script_text(o, c, paths); !why.empty()) return why;
  if (std::string why = check_store_owner(c, paths); !why.empty()) return why;
  if (find_in_path("sbatch").empty() && !o.dry_run) return no_sbatch_message(o, c);
  return check_partition(o, io);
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

Ending submit(const SubmitOptions& o, const Console& io) {
  auto c = campaign_to_submit(o, io);
  if (!c) return Ending::bad_input;
  const std::string store = absolute_path(c->store);
  const StorePaths paths = StorePaths::of(store);
  TaskShape shape;
  if (std::string why = check_submission(o, *c, paths, &shape, io); !why.empty()) return refuse(io, why);
  if (std::string why = make_slurm_folders(paths, store); !why.empty()) return refuse(io, why);
  warn_if_node_local(store, io);
  if (std::string why = store_in_use(paths, store); !why.empty()) return refuse(io, why);
  {  // a store without its run files (copied without x.d/): its runs are written back, not submitted again
    std::string note;
    const auto restored = restore_run_files(paths, c->name, &note);
    if (!restored.empty())
      std::fprintf(io.out, "restored %zu run file(s) from the store into %s (their runs are finished)\n", restored.size(),
                  shell_quote(paths.runs).c_str());
    if (!note.empty()) std::fprintf(io.out, "warning: %s\n", note.c_str());
  }

  PendingRuns pending = runs_to_submit(*c, paths);
  keep_campaign_text(paths, *c, io);
  if (pending.runs.empty()) {
    std::fprintf(io.out, "campaign '%s': all %zu runs are finished (%d failed); nothing to submit. Collate: talus collate %s\n",
                c->name.c_str(), pending.campaign_runs, pending.failed_before, store.c_str());
    return Ending::ok;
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
    return refuse(io, why);
  print_submission(s, o, *c, paths, shape, pending, io);
  if (o.dry_run) {
    std::fprintf(io.out, "dry run: would submit\n  sbatch --parsable %s %s\n  sbatch --parsable "
                "--dependency=afterany:<array job id> %s\n",
                s.array_arg.c_str(), s.array_sh.c_str(), s.collate_sh.c_str());
    return Ending::ok;
  }
  return submit_jobs(s, paths, find_in_path("sbatch"), io);
}

}  // namespace talus
