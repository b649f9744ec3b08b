#include "study/cli/commands.hpp"
#include "study/cli/exit_codes.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>

#include "study/cli/bench.hpp"
#include "study/cli/collate.hpp"
#include "study/cli/export.hpp"
#include "study/cli/profile.hpp"
#include "study/cli/run.hpp"
#include "study/cli/simulate.hpp"
#include "study/cli/status.hpp"
#include "study/cli/store_argument.hpp"
#include "study/cli/summary.hpp"
#include "study/cluster/submission.hpp"
#include "study/store/provenance.hpp"
#include "study/store/store.hpp"
#include "study/campaign/strict_yaml.hpp"

namespace talus {

namespace {

using namespace cli;  // exit codes, error(), load_campaign_or_report(), lock_or_report()

// A whole number from 1 to max, said in words (CLI11's PositiveNumber answers 0 with a range up to
// DBL_MAX, printed in full: 309 digits).
CLI::Validator count_from_one(long long max, const std::string& what) {
  return CLI::Validator(
      [max, what](std::string& in) -> std::string {
        long long v = 0;
        const auto [ptr, ec] = std::from_chars(in.data(), in.data() + in.size(), v);
        if (ec == std::errc() && ptr == in.data() + in.size() && v >= 1 && v <= max) return "";
        return "'" + in + "' is not allowed: " + what + " is a whole number from 1 to " + std::to_string(max);
      },
      "1.." + std::to_string(max));
}

// A finite number >= 0 (instead of NonNegativeNumber, whose message quotes DBL_MAX in full).
CLI::Validator non_negative(const std::string& what) {
  return CLI::Validator(
      [what](std::string& in) -> std::string {
        double v = 0;
        const auto [ptr, ec] = std::from_chars(in.data(), in.data() + in.size(), v);
        if (ec == std::errc() && ptr == in.data() + in.size() && std::isfinite(v) && v >= 0) return "";
        return "'" + in + "' is not allowed: " + what + " is a number >= 0";
      },
      ">= 0");
}

// What checkpoint_minutes: accepts in a campaign file (study/campaign/campaign_file.cpp): a number from 0 (at every
// progress tick) to 1e6.
CLI::Validator checkpoint_minutes_range() {
  return CLI::Validator(
      [](std::string& in) -> std::string {
        double v = 0;
        const auto [ptr, ec] = std::from_chars(in.data(), in.data() + in.size(), v);
        if (ec == std::errc() && ptr == in.data() + in.size() && v >= 0 && v <= 1e6) return "";
        return "'" + in + "' is not allowed: --checkpoint-minutes is how often running jobs save a checkpoint, a "
               "number >= 0 (0: at every progress tick) and at most 1e6, e.g. 3 (as checkpoint_minutes: in a "
               "campaign file)";
      },
      "[0, 1e6]");
}

// A command or option that is not one, and what was likely meant ("talus simualte": "did you mean
// 'simulate'?"), as the campaign checker suggests keys (yaml::did_you_mean); "" when every word is known
// (CLI11 then parses, and reports anything else in its own words).
std::string typo_hint(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return "";  // --version, --help
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  CLI::App* sub = nullptr;
  for (CLI::App* s : app.get_subcommands({}))
    if (s->get_name() == first) sub = s;
  if (!sub) {
    std::string list;
    for (const auto& c : commands) list += (list.empty() ? "" : ", ") + c;
    return "'" + first + "' is not a talus command" + yaml::did_you_mean(first, commands) + " (commands: " + list +
           "; talus --help says what each does)";
  }
  std::vector<std::string> names;  // the command's long options, with their dashes
  for (const CLI::Option* opt : sub->get_options())
    for (const auto& l : opt->get_lnames()) names.push_back("--" + l);
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;  // (what follows is not options)
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    return first + ": '" + name + "' is not an option of talus " + first + yaml::did_you_mean(name, names) +
           " (talus " + first + " --help lists them)";
  }
  return "";
}

// What the command line says: every command's options, and which command was given.
struct CommandLine {
  CLI::App *run = nullptr, *submit = nullptr, *status = nullptr, *summary = nullptr, *collate = nullptr,
           *profile = nullptr, *simulate = nullptr, *bench = nullptr, *exp = nullptr;
  RunOptions ro;
  CLI::Option* run_store = nullptr;  // (given, perhaps as '')
  SubmitOptions so;
  std::string store;  // of status, summary, collate and profile
  std::string format = "table";
  bool drop_missing = false;
  bool accept_unsealed = false;
  SimulateOptions sim;
  int64_t bench_particles = 10000;
  uint64_t bench_steps = 2000;
  int bench_threads = 1;
  double bench_bo = 0;
  std::string bench_cache = ".cache/bench", bench_trace;
  ExportOptions xo;
  CLI::Option* exp_k = nullptr;
};

void add_run(CLI::App& app, CommandLine& c) {
  RunOptions& ro = c.ro;
  auto* run = c.run = app.add_subcommand("run", "run or resume a campaign (exit 0 done, 1 a run failed, 2 bad input, 71 out of memory, "
                                                 "75 disk full, 130 stopped)");
  run->add_option("campaign", ro.campaign, "campaign YAML file")->required();
  c.run_store =
      run->add_option("--store", ro.store, "store file (default: the campaign's store:, else results/<name>.h5)");
  run->add_option("--jobs,-j", ro.jobs, "runs at once (default: cores / threads)")
      ->check(count_from_one(100000, "--jobs (runs at once)"));
  run->add_option("--threads,-t", ro.threads, "OpenMP threads per run (default: the campaign's threads:, else 1)")
      ->check(count_from_one(100000, "--threads (threads per run)"));
  run->add_flag("--retry-failed", ro.retry_failed, "run the failed runs again");
  run->add_option("--checkpoint-minutes", ro.checkpoint_minutes,
                  "checkpoint running jobs this often (default: the campaign's checkpoint_minutes:, else 3)")
      ->check(checkpoint_minutes_range());
  // Hidden: what each array task of `talus submit` runs (<store>.d/slurm/array.sh).
  run->add_option("--task", ro.task, "array task I: run the runs of index i = I mod M")->group("");
  run->add_option("--tasks", ro.tasks, "array tasks M")->group("")->check(count_from_one(1000000, "--tasks"));
  run->add_option("--task-runs", ro.task_runs, "the run ids of the submission, one a line")->group("");
}

void add_submit(CLI::App& app, CommandLine& c) {
  SubmitOptions& so = c.so;
  auto* submit = c.submit = app.add_subcommand("submit", "run a campaign as a SLURM job array, collated into the store "
                                              "(docs/cluster.md; exit 0 submitted, 2 bad input)");
  submit->add_option("campaign", so.campaign, "campaign YAML file")->required();
  submit->add_option("--store", so.store, "store file (default: the campaign's store:, else results/<name>.h5)");
  submit->add_option("--partition,-p", so.partition, "SLURM partition (default: the cluster's default)");
  submit->add_option("--time", so.time, "time limit of each array task, HH:MM:SS or D-HH:MM:SS");
  submit->add_option("--cpus-per-task,-c", so.cpus_per_task,
                     "CPUs of each array task (default: threads per run); a task runs cpus/threads runs at once")
      ->check(count_from_one(100000, "--cpus-per-task"));
  submit->add_option("--threads,-t", so.threads, "OpenMP threads per run (default: the campaign's threads:, else 1)")
      ->check(count_from_one(100000, "--threads (threads per run)"));
  submit->add_option("--runs-per-task", so.runs_per_task, "runs of each array task (default: cpus / threads)")
      ->check(count_from_one(100000, "--runs-per-task"));
  submit->add_option("--max-parallel,-K", so.max_parallel, "array tasks running at once (sbatch --array=...%K)")
      ->check(count_from_one(1000000, "--max-parallel"));
  submit->add_option("--setup", so.setup, "shell line run before talus in each job, e.g. 'module load hdf5'; repeatable");
  submit->add_option("--account,-A", so.account, "SLURM account to charge (sbatch --account)");
  submit->add_option("--mem", so.mem, "memory of each array task, e.g. 4G (sbatch --mem)");
  submit->add_option("--qos", so.qos, "quality of service (sbatch --qos)");
  submit->add_option("--constraint,-C", so.constraint, "node features, e.g. 'avx512' (sbatch --constraint)");
  submit->add_option("--sbatch", so.sbatch,
                     "one more #SBATCH line for each job, e.g. --sbatch mail-type=END or --sbatch=--gres=gpu:1; repeatable");
  submit->add_flag("--dry-run", so.dry_run, "write the job scripts and show the sbatch commands, submit nothing");
}

// status, summary, collate and profile: the commands that read a store (or a run file).
void add_store_readers(CLI::App& app, CommandLine& c) {
  auto* status = c.status = app.add_subcommand("status", "done / running / failed / pending runs of a store, or one run file");
  status->add_option("store", c.store, "store file, or one run file (talus simulate --out)")->required();

  auto* summary = c.summary = app.add_subcommand("summary", "per-run table and the fits of a store, or one run file's row");
  summary->add_option("store", c.store, "store file, or one run file (talus simulate --out)")->required();
  summary->add_option("--format,-f", c.format, "table | csv | markdown")
      ->check(CLI::IsMember({"table", "csv", "markdown"}));

  auto* collate = c.collate = app.add_subcommand("collate", "rebuild the store from its run files (<store>.d/runs/*.h5)");
  collate->add_option("store", c.store, "store file")->required();
  collate->add_flag("--drop-missing-runs", c.drop_missing,
                    "drop the store's runs that have no run file (by default they are written back to run files)");

  auto* profile = c.profile = app.add_subcommand("profile", "where a run's wall time went, by phase, with each phase's "
                                               "particle-steps/s; or summed over a store's runs");
  profile->add_option("file", c.store, "run file (talus simulate --out, <store>.d/runs/<run_id>.h5) or store")->required();
}

// Run files without a seal (older Talus, other programs): not results, unless asked (docs/store.md).
void add_accept_unsealed(CommandLine& c) {
  for (auto* sub : {c.run, c.submit, c.status, c.summary, c.collate, c.profile})
    sub->add_flag("--accept-unsealed", c.accept_unsealed,
                  "read run files that carry no seal as results, with a warning (their numbers are unchecked)");
}

void add_simulate(CLI::App& app, CommandLine& c) {
  SimulateOptions& sim = c.sim;
  auto* simulate = c.simulate = app.add_subcommand("simulate", "one run with the paper's defaults (exit 0 done, 1 the run failed, "
                                                  "2 bad input, 71 out of memory, 75 disk full, 130 stopped: the "
                                                  "same command resumes)");
  simulate->add_option("--set,-s", sim.sets, "key=value: a run parameter (see --list); repeatable")->take_all();
  simulate->add_option("--out,-o", sim.out, "run file to write (default run.h5); checkpoint beside it, <out>.ckpt");
  simulate->add_option("--threads,-t", sim.threads, "OpenMP threads (default: every core, one below 500 grains)")
      ->check(count_from_one(100000, "--threads"));
  simulate->add_flag("--force", sim.force, "overwrite --out if it exists");
  simulate->add_flag("--list", sim.list, "list every parameter with its default, unit and range");
}

void add_bench(CLI::App& app, CommandLine& c) {
  auto* bench = c.bench = app.add_subcommand("bench", "particle-steps per second of the collapse kernel");
  bench->add_option("--particles,-n", c.bench_particles, "mobile particles")->check(count_from_one(10000000, "--particles"));
  bench->add_option("--steps,-s", c.bench_steps, "timed steps")->check(count_from_one(1000000000000LL, "--steps"));
  bench->add_option("--threads,-t", c.bench_threads, "OpenMP threads")->check(count_from_one(100000, "--threads"));
  bench->add_option("--bo", c.bench_bo, "Bond number")->check(non_negative("--bo"));
  bench->add_option("--cache", c.bench_cache, "directory of cached settled columns ('' for none)");
  bench->add_option("--trace", c.bench_trace, "write each thread's work and wait in each step to this CSV");
}

void add_export(CLI::App& app, CommandLine& c) {
  ExportOptions& xo = c.xo;
  auto* exp = c.exp = app.add_subcommand("export", "a run file's snapshots as extended XYZ (OVITO) or a LAMMPS dump");
  exp->add_option("run", xo.run_file, "run file with snapshots (talus simulate --set snapshots=K), or a store with --run")->required();
  exp->add_option("--run", xo.run_id, "with a campaign store: the run whose run file to export");
  exp->add_option("--format,-f", xo.format, "xyz | lammps")->check(CLI::IsMember({"xyz", "lammps"}));
  exp->add_option("--plane", xo.plane, "xz (as the run: y = 0) | xy (z = 0: a 2-D LAMMPS model)")
      ->check(CLI::IsMember({"xz", "xy"}));
  exp->add_flag("--force", xo.force, "overwrite the output file if it exists");
  c.exp_k = exp->add_option("--snapshot,-k", xo.snapshot, "only snapshot K (0 = release; -1 = the last)");
  exp->add_flag("--all", xo.all, "every snapshot, one frame each (the default)")->excludes(c.exp_k);
  exp->add_option("--out,-o", xo.out, "file to write (default: the run file's name with .xyz or .dump)");
}

// The command given, run: its exit code.
int run_command_given(CommandLine& c) {
  c.ro.store_given = c.run_store->count() > 0;
  accept_unsealed_run_files(c.accept_unsealed, [](const std::string& m) { error("warning: " + m); });
  if (*c.run) return cmd_run(c.ro);
  if (*c.submit) return cli::exit_code(talus::submit(c.so, cli::console()));
  if (*c.status || *c.summary || *c.collate || *c.profile) {
    const std::optional<std::string> path = store_named_by(c.store);
    if (!path) return kExitInput;
    if (*c.status) return cmd_status(*path);
    if (*c.summary) return cmd_summary(*path, c.format);
    if (*c.collate) return cmd_collate(*path, c.drop_missing);
    return cmd_profile(*path);
  }
  if (*c.simulate) return cmd_simulate(c.sim);
  if (*c.exp) {
    if (!c.exp_k->count()) c.xo.all = true;
    return cmd_export(c.xo);
  }
  if (*c.bench)
    return cmd_bench(c.bench_particles, c.bench_steps, c.bench_threads, c.bench_bo, c.bench_cache, c.bench_trace);
  return kExitInput;
}

}  // namespace

int talus_main(int argc, char** argv) {
  CLI::App app{"talus: 2-D DEM of brittle granular column collapse, and parameter studies of it"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());
  CommandLine c;
  add_run(app, c);
  add_submit(app, c);
  add_store_readers(app, c);
  add_accept_unsealed(c);
  add_simulate(app, c);
  add_bench(app, c);
  add_export(app, c);
  if (std::string hint = typo_hint(app, argc, argv); !hint.empty()) return refuse(hint);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitInput;
  }
  try {
    return run_command_given(c);
  } catch (const NoSpace& e) {
    error(no_space_message(e.what()));
    return kExitNoSpace;
  } catch (const std::bad_alloc&) {
    error(no_memory_message("talus ran out of memory"));
    return kExitNoMemory;
  } catch (const std::exception& e) {
    error(e.what());
    return kExitFailed;
  }
}

}  // namespace talus
