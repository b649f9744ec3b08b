#include "study/cluster/job_script.hpp"

#include <filesystem>
#include <regex>
#include <utility>

#include "study/common/text.hpp"

namespace fs = std::filesystem;

namespace talus {

namespace {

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

}  // namespace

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

}  // namespace talus
