#include "study/cli/simulate.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <thread>

#include "study/cli/exit_codes.hpp"
#include "study/cli/terminal.hpp"
#include "study/campaign/cost_model.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/lock.hpp"
#include "study/store/snapshot_file.hpp"
#include "study/common/output_path.hpp"
#include "study/queue/progress.hpp"
#include "study/run/run_job.hpp"
#include "study/campaign/run_limits.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/queue/stop_signals.hpp"
#include "study/store/store.hpp"
#include "study/campaign/strict_yaml.hpp"

namespace talus {

using namespace cli;  // exit codes, error()

int recommended_threads(int64_t particles) {
  if (particles < 500) return 1;
  return machine_cores();
}

std::string simulate_checkpoint_path(const std::string& out) { return out + ".ckpt"; }
std::string simulate_lock_path(const std::string& out) { return out + ".lock"; }

namespace {

int list_parameters() {
  std::printf("%-22s %-12s %-8s %-18s %s\n", "key", "default", "unit", "range", "description");
  RunSpec d;
  for (const auto& p : run_param_table())
    std::printf("%-22s %-12s %-8s %-18s %s\n", p.name.c_str(), yaml::format_number(p.get(d)).c_str(), p.unit.c_str(),
                p.range_text().c_str(), p.description.c_str());
  return kExitOk;
}

// "" or why --out cannot be written now (checked before any work: nothing is written on refusal).
std::string check_out(const SimulateOptions& o) {
  if (std::string why = check_output_file(o.out, "run.h5"); !why.empty()) return why;
  std::error_code ec;
  if (std::filesystem::exists(o.out, ec) && !o.force)
    return "the file exists: give --force to overwrite it, or another --out";
  // What is written beside it: the checkpoint (read back on a resume), the lock, the viewers' index.
  for (const std::string& beside : {simulate_checkpoint_path(o.out), simulate_lock_path(o.out), xdmf_path_for(o.out)}) {
    if (std::filesystem::is_symlink(beside, ec) && beside == simulate_lock_path(o.out))
      return beside + " is a symbolic link: talus locks only a regular file of its own; remove the link";
    if (std::string why = not_a_regular_file(beside); !why.empty()) return beside + " " + why;
  }
  return "";
}

// The output's lock, held for the whole run: a second `talus simulate --out` of the same file is
// refused while the first runs, instead of overwriting its result. Removed (under the lock) at the end.
class OutLock {
 public:
  explicit OutLock(const std::string& path) : path_(path), lock_(path, path) {}
  ~OutLock() { remove_file(path_); }  // (before the flock is dropped: a waiter then finds a new file)

 private:
  std::string path_;
  StoreLock lock_;
};

// The run of --set, checked as a campaign's runs are: "" or why not (nothing is written on refusal).
std::string check_settings(const SimulateOptions& o, RunSpec& spec) {
  for (const auto& s : o.sets)
    if (std::string m = apply_setting(spec, s); !m.empty()) return m;
  for (const std::string& why : {spec.engine.check(), spec.analysis.check(), cost_problem(spec.engine)})
    if (!why.empty()) return "--set: " + why;
  assign_id(spec);  // (the memory message names the run)
  if (std::string why = memory_problem({spec}, 1, available_memory()); !why.empty()) return "--set: " + why;
  if (std::string why = check_out(o); !why.empty()) return "simulate --out " + o.out + ": " + why;
  return "";
}

// Takes the output's lock: "" or why not. NoSpace goes on up (exit 75).
std::string lock_out(const SimulateOptions& o, std::optional<OutLock>& out_lock) {
  try {
    out_lock.emplace(simulate_lock_path(o.out));
  } catch (const LockBusy&) {
    const std::string who = lock_holder(simulate_lock_path(o.out));
    return "simulate --out " + o.out + ": another talus simulate is writing it" + (who.empty() ? "" : " (" + who + ")") +
           "; wait for it to end, or give another --out (lock file: " + simulate_lock_path(o.out) + ")";
  } catch (const NoSpace&) {
    throw;
  } catch (const std::runtime_error& e) {
    return "simulate --out " + o.out + ": " + e.what();
  }
  if (std::filesystem::exists(o.out) && !o.force)  // finished by another one since the check
    return "simulate --out " + o.out + ": the file exists: give --force to overwrite it, or another --out";
  return "";
}

// The job's threads (at most the cores, with a warning), its checkpoint and its stop request.
JobContext job_context(const SimulateOptions& o, const RunSpec& spec) {
  JobContext ctx;
  ctx.threads = o.threads > 0 ? o.threads : recommended_threads(spec.engine.particles);
  if (const int cores = machine_cores(); ctx.threads > cores) {  // more would only wait on each other
    error("warning: --threads " + std::to_string(ctx.threads) + " is more than the " + std::to_string(cores) +
          " core(s) of this machine; running with " + std::to_string(cores));
    ctx.threads = cores;
  }
  ctx.stop = &stop_requested();
  ctx.checkpoint_file = simulate_checkpoint_path(o.out);
  ctx.checkpoint_minutes = o.checkpoint_minutes;
  return ctx;
}

// The run, with its progress line; nullopt when memory ran out (not the run's result: the checkpoint
// stays and the same command resumes). The status line and its bar go to stderr (redrawn when it is a
// terminal, a plain line every 10 s otherwise), so that stdout holds what the run says and its result.
std::optional<JobOutcome> run_with_progress(const RunSpec& spec, JobContext& ctx) {
  StreamStatus status(stderr, stdout);
  Progress progress(1, 0, 1, nullptr, &status);
  progress.plan(plan_runs({spec}, CostModel(), nullptr));  // the prior alone: no store to learn from
  progress.show_bar(true);
  ctx.on_progress = [&](const JobProgress& p) { progress.update(0, p); };
  ctx.on_event = [&](const std::string& e) { progress.event(e); };
  try {
    return run_job(spec, ctx);
  } catch (const std::bad_alloc&) {
    return std::nullopt;
  }
}

// How the run ended, said, and its exit code; a finished run's file written.
int report_outcome(const std::optional<JobOutcome>& out, const JobContext& ctx, const std::string& out_path) {
  if (!out) {
    error(no_memory_message("the run ran out of memory") +
          (file_exists(ctx.checkpoint_file) ? " (its checkpoint is " + ctx.checkpoint_file + ")" : ""));
    return kExitNoMemory;
  }
  if (out->end == JobEnd::Interrupted) {
    if (file_exists(ctx.checkpoint_file))
      error("stopped; checkpoint kept in " + ctx.checkpoint_file + ": the same command resumes the run");
    else
      error("stopped before the first checkpoint; nothing written");
    return kExitStopped;
  }
  write_run_file(out_path, out->record);
  remove_file(ctx.checkpoint_file);  // after the run file: a kill between the two loses nothing
  const RunResult& r = out->record.result;
  std::printf("%s (%s) in %.1f s: L0 = %.4g m, H0 = %.4g m, a = %.4g, L_inf = %.4g m, eta = %.4g, phi = %.4g, "
              "eps_inf = %.4g, steps = %llu\n",
              status_word(out->record.status), r.outcome.c_str(), out->record.wall_s, r.L0, r.H0, r.a, r.L_inf, r.eta,
              r.phi, r.eps_inf, (unsigned long long)r.steps);
  if (out->record.status == RunStatus::failed) {
    error("the run failed: " + r.failure);
    return kExitFailed;
  }
  return kExitOk;
}

}  // namespace

int cmd_simulate(const SimulateOptions& o) {
  if (o.list) return list_parameters();
  RunSpec spec;
  if (std::string why = check_settings(o, spec); !why.empty()) return refuse(why);
  std::optional<OutLock> out_lock;
  if (std::string why = lock_out(o, out_lock); !why.empty()) return refuse(why);
  install_stop_handlers();
  JobContext ctx = job_context(o, spec);
  std::printf("talus simulate: run %s (N = %lld, a = %g, Bo = %g), %d thread(s)%s -> %s\n", spec.id.c_str(),
              (long long)spec.engine.particles, spec.engine.a, spec.engine.bo, ctx.threads,
              o.threads > 0 ? "" : " (README \"Threads\": every core, one below 500 grains)", o.out.c_str());
  flush_stdout();
  return report_outcome(run_with_progress(spec, ctx), ctx, o.out);
}

std::string apply_setting(RunSpec& spec, const std::string& setting) {
  auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0)
    return "--set " + setting + ": expected key=value, e.g. --set particles=2000";
  std::string key = setting.substr(0, eq), value = setting.substr(eq + 1);
  const RunParam* p = find_run_param(key);
  if (!p) {
    const RunParam* alias = param_of_alias(key);
    return "--set " + setting + ": unknown parameter '" + key + "'" +
           (alias ? "; did you mean '" + alias->name + "'?" : yaml::did_you_mean(key, run_param_names())) +
           " (talus simulate --list shows every parameter)";
  }
  double v = 0;
  if (p->choices) {  // a model choice takes its word
    if (!p->choice_value(value, v))
      return "--set " + setting + ": '" + value + "' is not a value of " + key + "; valid values: " + p->range_text();
    p->set(spec, v);
    return "";
  }
  const char* b = value.data();
  const char* e = b + value.size();
  if (value.size() > 1 && value[0] == '+' && value[1] != '-') ++b;  // "+5", as a campaign file reads it
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (value.empty() || ec != std::errc() || ptr != e || !std::isfinite(v))
    return "--set " + setting + ": " + key + " must be a finite number in " + p->range_text() + ", not '" + value +
           "'";
  if (p->integer) {  // judged on the exact text: past 2^53 a double rounds (...993 would run as ...992)
    errno = 0;
    char* end = nullptr;
    const long double exact = std::strtold(value.c_str(), &end);
    if (errno == 0 && end == value.c_str() + value.size() && exact != static_cast<long double>(v))
      return "--set " + setting + ": " + value + " is outside " + p->range_text() + "; valid values of " + key +
             ": an integer in " + p->range_text();
  }
  if (std::string why = p->check(v); !why.empty())
    return "--set " + setting + ": " + why + "; valid values of " + key + ": " + (p->integer ? "an integer in " : "") +
           p->range_text() + (p->unit.empty() || p->unit == "1" || p->unit == "-" ? "" : " " + p->unit);
  p->set(spec, v);
  return "";
}

}  // namespace talus
