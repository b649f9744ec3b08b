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

#include "study/run/bench_column.hpp"
#include "study/campaign/campaign_file.hpp"
#include "study/cli/export.hpp"
#include "study/campaign/cost_model.hpp"
#include "study/common/atomic_file.hpp"
#include "study/cli/run.hpp"
#include "study/store/lock.hpp"
#include "study/common/output_path.hpp"
#include "study/queue/progress.hpp"
#include "study/store/provenance.hpp"
#include "study/cli/run_file_report.hpp"
#include "study/run/run_job.hpp"
#include "study/cli/profile.hpp"
#include "study/store/seal.hpp"
#include "study/cli/simulate.hpp"
#include "study/store/store_owner.hpp"
#include "study/cluster/slurm_store.hpp"
#include "study/cluster/submission.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "study/common/text.hpp"
#include "study/common/wait_policy.hpp"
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

// What checkpoint_minutes: accepts in a campaign file (study/campaign_spec.cpp): a number from 0 (at every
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

// ---- campaign text of a store ---------------------------------------------------------------
std::optional<CampaignSpec> campaign_of_store(const StorePaths& paths, std::string* why) {
  std::string text, label;
  if (auto t = read_file(paths.campaign)) {
    text = *t;
    label = paths.campaign;
  } else if (file_exists(paths.store)) {
    try {
      text = read_store_summary(paths.store).campaign_text;
      label = paths.store + ":/campaign_text";
    } catch (const DamagedFile& e) {
      *why = std::string(e.what()) + "; without " + paths.campaign +
             " its campaign is not known: `talus run CAMPAIGN.yaml --store " + paths.store +
             "` (with its campaign file) rebuilds it from its run files";
      return std::nullopt;
    } catch (const std::exception& e) {
      *why = e.what();
      return std::nullopt;
    }
  } else {
    *why = "no store " + paths.store + " (and no " + paths.campaign + ")";
    return std::nullopt;
  }
  try {
    CampaignSpec c = parse_campaign(text, label);
    c.store = paths.store;
    return c;
  } catch (const InputError& e) {
    *why = std::string("the store's campaign text does not parse: ") + e.what();
    return std::nullopt;
  }
}

// ---- talus status ----------------------------------------------------------------------------
// What status, summary, collate and profile read: a store or a run file as given, or, for a campaign file
// (the name users type first, since it is what they ran), the store that campaign writes to. A campaign
// file that does not load is reported as talus run would report it.
static std::optional<std::string> store_named_by(const std::string& arg) {
  const auto ends_with = [&](const std::string& tail) {
    return arg.size() > tail.size() && arg.compare(arg.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (!ends_with(".yaml") && !ends_with(".yml")) return arg;
  const std::optional<CampaignSpec> c = load_campaign_or_report(arg);
  if (!c) return std::nullopt;
  std::fprintf(stderr, "talus: %s is a campaign file; reading its store %s\n", arg.c_str(), c->store.c_str());
  return c->store;
}

int cmd_status(const std::string& store) {
  if (auto run = run_file_at(store, nullptr)) return status_of_run_file(store, *run);  // one run file
  const StorePaths paths = StorePaths::of(store);
  std::string why;
  auto c = campaign_of_store(paths, &why);
  if (!c) {
    error(why);
    return kExitInput;
  }
  const bool held = lock_is_held(paths.lock, paths.dir);
  std::map<std::string, RunRecord> recs;
  std::vector<std::string> unreadable;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string w;
    if (auto r = try_read_run_file(paths.runs + "/" + name, false, &w)) recs[r->run_id] = *r;
    else unreadable.push_back(w);
  }
  std::string store_damage;
  if (file_exists(paths.store))
    if (SealCheck seal = check_seal(paths.store); seal.state == SealState::Damaged) store_damage = seal.why;
  std::vector<std::string> done, stable, failed, running, pending;
  std::set<std::string> seen;
  std::map<std::string, const RunSpec*> spec_of;
  std::vector<std::string> all_ids;
  for (const auto& r : c->runs) all_ids.push_back(r.id);
  const std::set<std::string> in_tasks = runs_running_in_tasks(paths, all_ids);  // talus submit's array tasks
  for (const auto& r : c->runs) {
    if (!seen.insert(r.id).second) continue;
    spec_of[r.id] = &r;
    auto it = recs.find(r.id);
    if (it != recs.end()) {
      const std::string& s = it->second.status;
      (s == "done" ? done : s == "stable" ? stable : failed).push_back(r.id);
    } else if ((held && file_exists(paths.checkpoint(r.id))) || in_tasks.count(r.id)) {
      running.push_back(r.id);
    } else {
      pending.push_back(r.id);
    }
  }
  int others = 0;
  for (const auto& [id, rec] : recs)
    if (!seen.count(id)) ++others;
  std::printf("store %s: campaign '%s', %zu runs: %zu done, %zu stable, %zu failed, %zu running, %zu pending\n",
              paths.store.c_str(), c->name.c_str(), seen.size(), done.size(), stable.size(), failed.size(),
              running.size(), pending.size());
  if (held) {
    const std::string who = lock_holder(paths.lock);
    std::printf("runner: %s\n", who.empty() ? "a talus run that holds the store's folder (its lock file was removed; "
                                              "it writes it again at its next store update)"
                                            : who.c_str());
  }
  else if (!in_tasks.empty()) std::printf("runner: talus submit's array tasks (%zu run(s) locked)\n", in_tasks.size());
  else std::printf("runner: none (talus run on the campaign resumes it)\n");
  print_slurm_status(paths, cli::console());
  auto label = [&](const std::string& id) {
    auto it = spec_of.find(id);
    return it == spec_of.end() || it->second->label.empty() ? std::string() : " (" + it->second->label + ")";
  };
  if (!failed.empty()) {
    std::printf("failed:\n");
    for (const auto& id : failed)
      std::printf("  %s%s: %s: %s\n", id.c_str(), label(id).c_str(), recs[id].result.outcome.c_str(),
                  recs[id].result.failure.c_str());
  }
  if (!running.empty()) {
    std::printf("running:\n");
    for (const auto& id : running) std::printf("  %s%s\n", id.c_str(), label(id).c_str());
  }
  if (!pending.empty()) {
    std::printf("pending:\n");
    std::size_t shown = 0;
    for (const auto& id : pending) {
      if (++shown > 20) {
        std::printf("  ... and %zu more\n", pending.size() - 20);
        break;
      }
      bool ck = file_exists(paths.checkpoint(id));
      std::printf("  %s%s%s\n", id.c_str(), label(id).c_str(), ck ? " [checkpoint: resumes]" : "");
    }
  }
  if (others)
    std::printf("%d more run file(s) not in the current campaign text (kept in %s, left out of /summary and the "
                "fits)\n", others, paths.runs.c_str());
  // A damaged file is news: said on stderr. The exit code is 0 only when every run of the campaign is
  // finished and not failed (README: 1 when a run failed or is not finished yet).
  for (const auto& u : unreadable)
    error("damaged or unreadable run file, not counted (the next talus run moves it aside and runs its run "
          "again): " + u);
  if (!store_damage.empty())
    error("store " + paths.store + " is damaged: " + store_damage + "; `talus collate " + paths.store +
          "` (or the next talus run) rebuilds it from its run files, which are the numbers above");
  const bool complete = failed.empty() && running.empty() && pending.empty();
  return complete && unreadable.empty() && store_damage.empty() ? kExitOk : kExitFailed;
}

// ---- talus summary ---------------------------------------------------------------------------
int cmd_summary(const std::string& store, const std::string& format_name) {
  TableFormat format = format_name == "csv" ? TableFormat::Csv
                       : format_name == "markdown" ? TableFormat::Markdown
                                                   : TableFormat::Table;
  if (auto run = run_file_at(store, nullptr)) return summary_of_run_file(store, *run, format);  // one run file
  const StorePaths paths = StorePaths::of(store);
  StoreSummary s;
  try {
    s = read_store_summary(paths.store);
  } catch (const DamagedFile& e) {
    error(std::string(e.what()) + "; " +
          (list_files(paths.runs, ".h5").empty()
               ? "it has no run files (" + paths.runs + ") to rebuild it from: restore it from a copy"
               : "rebuild it from its run files with `talus collate " + paths.store + "`"));
    return kExitInput;
  } catch (const StoreError& e) {
    error(e.what());
    return kExitInput;
  }
  if (lock_is_held(paths.lock, paths.dir))
    for (auto& r : s.rows)
      if (r.status == "pending" && file_exists(paths.checkpoint(r.run_id))) r.status = "running";
  if (format != TableFormat::Csv)
    std::printf("%s campaign '%s' (%s), %zu runs\n\n", format == TableFormat::Markdown ? "##" : "store",
                s.name.c_str(), s.campaign_hash.c_str(), s.rows.size());
  std::fputs(format_rows(s.rows, format).c_str(), stdout);
  // csv stays machine-readable on stdout: the fits go to stderr.
  std::fputs(format_fits(s.fits, format).c_str(), format == TableFormat::Csv ? stderr : stdout);
  return kExitOk;
}

// ---- talus collate ---------------------------------------------------------------------------
int cmd_collate(const std::string& store, bool drop_missing) {
  const StorePaths paths = StorePaths::of(store);
  if (std::string why = not_a_regular_file(paths.store); !why.empty()) {
    error("store " + paths.store + ": " + why);
    return kExitInput;
  }
  std::string why;
  auto c = campaign_of_store(paths, &why);
  if (!c) {
    error(why);
    return kExitInput;
  }
  // Whose the store is: the sealed store says it; without one, the run files do (a campaign.yaml copied
  // from another store does not relabel it).
  if (std::string w = check_store_owner(*c, paths); !w.empty())
    return refuse(c->file == paths.campaign ? w + " (" + paths.campaign + " is not the store's campaign text: put the "
                                                      "store's own back, e.g. talus run ITS_CAMPAIGN.yaml --store " +
                                                      shell_quote(paths.store) + ")"
                                            : w);
  if (std::string w = check_folder_owner(*c, paths); !w.empty()) return refuse(w);
  if (std::string w = store_write_problem(paths); !w.empty()) return refuse(w);
  std::optional<StoreLock> lock;
  if (!lock_or_report(lock, paths.lock, paths.store, paths.dir)) return kExitInput;
  CollateReport rep;
  try {
    if (!drop_missing) {
      std::string note;
      const auto restored = restore_run_files(paths, c->name, &note);
      if (!restored.empty())
        std::printf("restored %zu run file(s) from the store, whose runs had none in %s (--drop-missing-runs drops "
                    "such runs instead)\n", restored.size(), paths.runs.c_str());
      if (!note.empty()) error("warning: " + note);
    }
    rep = regenerate_store(paths, *c, compute_fits);
  } catch (const NoSpace& e) {
    error(std::string(e.what()) + ". The store is as it was; free some space there, then collate again");
    return kExitNoSpace;
  }
  std::printf("collated %d run file(s) into %s (%d pending)\n", rep.runs, paths.store.c_str(), rep.pending);
  if (!rep.outside.empty())
    std::printf("left out: %zu run file(s) of runs not in the campaign text (kept in %s)\n", rep.outside.size(),
                paths.runs.c_str());
  // A run file that did not read lost its run's result: the run is pending again (exit 1).
  for (const auto& s : rep.skipped) error("skipped " + s + " (talus run runs it again)");
  return rep.skipped.empty() ? kExitOk : kExitFailed;
}

// ---- talus bench -----------------------------------------------------------------------------
// The per-step log of `talus bench --trace FILE` (read by bench/wait_windows.py): a CSV of each thread's
// work and wait in each timed step, the step numbered as the balancer counts its windows.
std::string bench_trace(const BenchResult& b) {
  std::string out = "# talus bench --trace: N = " + std::to_string(b.particles) + ", " + std::to_string(b.threads) +
                    " thread(s), " + std::to_string(b.steps) + " steps; window " +
                    std::to_string(LoadBalance::kWindow) + " steps\nstep,thread,work_us,wait_us\n";
  char line[128];
  for (std::size_t t = 0; t < b.step_work_us.size(); ++t)
    for (std::size_t s = 0; s < b.step_work_us[t].size(); ++s) {  // (the two logs are pushed together)
      std::snprintf(line, sizeof line, "%llu,%zu,%.2f,%.2f\n", (unsigned long long)(b.first_step + s), t,
                    double(b.step_work_us[t][s]), double(b.step_wait_us[t][s]));
      out += line;
    }
  return out;
}

// run_bench, with the settling's progress shown as talus run shows it (a first bench settles for minutes
// at N = 10 000); the status line is gone before the timed steps start.
BenchResult bench_with_settle_progress(const Params& p, uint64_t steps, int threads, const std::string& cache) {
  RunSpec spec;
  spec.engine = p;
  assign_id(spec);
  std::optional<Progress> progress;
  progress.emplace(1, 0, 1, nullptr, Progress::stdout_is_tty());
  PlannedRun settle{spec.id, p.particles, {CostModel().expected(p).settle, 0.0}, 0.0};
  settle.settle_alone = settle.cost.settle;
  progress->plan({settle});
  RunControl control;
  control.tick_steps = tick_steps_for(p.particles);
  control.on_tick = [&](const Simulation& s) {
    JobProgress jp;
    jp.run_id = spec.id;
    jp.label = "bench column";
    jp.phase = "settling";
    jp.time = s.time();
    jp.steps = s.steps();
    jp.particles = static_cast<int64_t>(s.particles().size());
    progress->update(0, jp);
    return true;
  };
  return run_bench(p, steps, threads, cache, control, [&] { progress.reset(); });
}

int cmd_bench(int64_t particles, uint64_t steps, int threads, double bo, const std::string& cache,
              const std::string& trace) {
  Params p;
  p.particles = particles;
  p.bo = bo;
  if (std::string why = p.check(); !why.empty()) {
    error("bench: " + why);
    return kExitInput;
  }
  if (!trace.empty()) {  // checked before the run: a bad path costs nothing and writes nothing
    if (std::string why = check_output_file(trace, "trace.csv"); !why.empty()) {
      error("bench --trace " + trace + ": " + why);
      return kExitInput;
    }
  }
  if (!cache.empty()) make_dirs(cache);
  BenchResult b = bench_with_settle_progress(p, steps, threads, cache);
  std::printf("talus bench: N = %lld mobile particles, Bo = %g, %llu steps, %d thread(s)%s\n",
              (long long)b.particles, bo, (unsigned long long)b.steps, b.threads,
              b.settled_from_cache ? " (settled column from the cache)" : "");
  if (b.threads > 1) std::printf("  %s\n", wait_policy_text().c_str());
  if (!b.settled_from_cache) std::printf("  settling: %.2f s\n", b.settle_seconds);
  std::printf("  %.4g particle-steps/s (%.3f s), %.2f pairs/particle, %zu neighbour rebuilds\n",
              b.particle_steps_per_s, b.seconds, b.pairs_per_particle, b.rebuilds);
  double tot = b.split.neighbour + b.split.force + b.split.integrate + b.split.other;
  if (tot > 0)
    std::printf("  split: neighbour %.1f%%, force %.1f%%, integrate %.1f%%, other %.1f%%\n",
                100 * b.split.neighbour / tot, 100 * b.split.force / tot, 100 * b.split.integrate / tot,
                100 * b.split.other / tot);
  // where each thread's time went (the two-thread analysis of docs/performance.md)
  for (std::size_t t = 0; t < b.split.thread.size(); ++t) {
    const PhaseTimes& ph = b.split.thread[t];
    const double other = b.seconds - ph.total();
    std::printf("  thread %zu: kick %.3f s, pack %.3f s, pairs %.3f s, wait %.3f s, gather %.3f s, rebuild %.3f s, "
                "split %.3f s, other %.3f s\n",
                t, ph.kick, ph.pack, ph.pairs, ph.wait, ph.gather, ph.rebuild, ph.split, other);
  }
  if (!b.work_median_us.empty()) {
    std::printf("  work a step:");
    for (std::size_t t = 0; t < b.work_median_us.size(); ++t)
      std::printf("%s thread %zu median %.1f us, 90th percentile %.1f us", t ? ";" : "", t, b.work_median_us[t],
                  b.work_p90_us[t]);
    std::printf("\n");
  }
  if (b.work_median_us.size() > 1)  // what the step's barrier costs from the threads' step-to-step scatter
    std::printf("  slowest thread over the mean, a step: %.1f us (correlation of threads 0 and 1's work %.2f; of their "
                "difference with the next step's %.2f)\n",
                b.barrier_excess_us, b.work_correlation, b.difference_lag1);
  if (b.shares.size() > 1) {  // the threads' shares of the loops, balanced to their measured speeds
    std::printf("  thread shares:");
    for (double sh : b.shares) std::printf(" %.3f", sh);
    std::printf("\n");
  }
  if (!trace.empty()) {
    write_file_atomic(trace, bench_trace(b));
    std::printf("  per-step log: %s (bench/wait_windows.py %s)\n", trace.c_str(), trace.c_str());
  }
  return kExitOk;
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

}  // namespace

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

int talus_main(int argc, char** argv) {
  CLI::App app{"talus: 2-D DEM of brittle granular column collapse, and parameter studies of it"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_text());

  RunOptions ro;
  auto* run = app.add_subcommand("run", "run or resume a campaign (exit 0 done, 1 a run failed, 2 bad input, 71 out of memory, "
                                                 "75 disk full, 130 stopped)");
  run->add_option("campaign", ro.campaign, "campaign YAML file")->required();
  auto* run_store =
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

  SubmitOptions so;
  auto* submit = app.add_subcommand("submit", "run a campaign as a SLURM job array, collated into the store "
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

  std::string store;
  auto* status = app.add_subcommand("status", "done / running / failed / pending runs of a store, or one run file");
  status->add_option("store", store, "store file, or one run file (talus simulate --out)")->required();

  std::string format = "table";
  auto* summary = app.add_subcommand("summary", "per-run table and the fits of a store, or one run file's row");
  summary->add_option("store", store, "store file, or one run file (talus simulate --out)")->required();
  summary->add_option("--format,-f", format, "table | csv | markdown")
      ->check(CLI::IsMember({"table", "csv", "markdown"}));

  auto* collate = app.add_subcommand("collate", "rebuild the store from its run files (<store>.d/runs/*.h5)");
  collate->add_option("store", store, "store file")->required();
  bool drop_missing = false;
  collate->add_flag("--drop-missing-runs", drop_missing,
                    "drop the store's runs that have no run file (by default they are written back to run files)");

  auto* profile = app.add_subcommand("profile", "where a run's wall time went, by phase, with each phase's "
                                               "particle-steps/s; or summed over a store's runs");
  profile->add_option("file", store, "run file (talus simulate --out, <store>.d/runs/<run_id>.h5) or store")->required();

  // Run files without a seal (older Talus, other programs): not results, unless asked (docs/store.md).
  bool accept_unsealed = false;
  for (auto* sub : {run, submit, status, summary, collate, profile})
    sub->add_flag("--accept-unsealed", accept_unsealed,
                  "read run files that carry no seal as results, with a warning (their numbers are unchecked)");


  SimulateOptions sim;
  auto* simulate = app.add_subcommand("simulate", "one run with the paper's defaults (exit 0 done, 1 the run failed, "
                                                  "2 bad input, 71 out of memory, 75 disk full, 130 stopped: the "
                                                  "same command resumes)");
  simulate->add_option("--set,-s", sim.sets, "key=value: a run parameter (see --list); repeatable")->take_all();
  simulate->add_option("--out,-o", sim.out, "run file to write (default run.h5); checkpoint beside it, <out>.ckpt");
  simulate->add_option("--threads,-t", sim.threads, "OpenMP threads (default: every core, one below 500 grains)")
      ->check(count_from_one(100000, "--threads"));
  simulate->add_flag("--force", sim.force, "overwrite --out if it exists");
  simulate->add_flag("--list", sim.list, "list every parameter with its default, unit and range");

  int64_t bp = 10000;
  uint64_t bs = 2000;
  int bt = 1;
  double bbo = 0;
  std::string bcache = ".cache/bench";
  auto* bench = app.add_subcommand("bench", "particle-steps per second of the collapse kernel");
  bench->add_option("--particles,-n", bp, "mobile particles")->check(count_from_one(10000000, "--particles"));
  bench->add_option("--steps,-s", bs, "timed steps")->check(count_from_one(1000000000000LL, "--steps"));
  bench->add_option("--threads,-t", bt, "OpenMP threads")->check(count_from_one(100000, "--threads"));
  bench->add_option("--bo", bbo, "Bond number")->check(non_negative("--bo"));
  bench->add_option("--cache", bcache, "directory of cached settled columns ('' for none)");
  std::string btrace;
  bench->add_option("--trace", btrace, "write each thread's work and wait in each step to this CSV");

  ExportOptions xo;
  auto* exp = app.add_subcommand("export", "a run file's snapshots as extended XYZ (OVITO) or a LAMMPS dump");
  exp->add_option("run", xo.run_file, "run file with snapshots (talus simulate --set snapshots=K), or a store with --run")->required();
  exp->add_option("--run", xo.run_id, "with a campaign store: the run whose run file to export");
  exp->add_option("--format,-f", xo.format, "xyz | lammps")->check(CLI::IsMember({"xyz", "lammps"}));
  exp->add_option("--plane", xo.plane, "xz (as the run: y = 0) | xy (z = 0: a 2-D LAMMPS model)")
      ->check(CLI::IsMember({"xz", "xy"}));
  exp->add_flag("--force", xo.force, "overwrite the output file if it exists");
  auto* exp_k = exp->add_option("--snapshot,-k", xo.snapshot, "only snapshot K (0 = release; -1 = the last)");
  exp->add_flag("--all", xo.all, "every snapshot, one frame each (the default)")->excludes(exp_k);
  exp->add_option("--out,-o", xo.out, "file to write (default: the run file's name with .xyz or .dump)");
  if (std::string hint = typo_hint(app, argc, argv); !hint.empty()) return refuse(hint);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitInput;
  }
  try {
    ro.store_given = run_store->count() > 0;
    accept_unsealed_run_files(accept_unsealed);
    if (*run) return cmd_run(ro);
    if (*submit) return cli::exit_code(talus::submit(so, cli::console()));
    if (*status || *summary || *collate || *profile) {
      const std::optional<std::string> path = store_named_by(store);
      if (!path) return kExitInput;
      if (*status) return cmd_status(*path);
      if (*summary) return cmd_summary(*path, format);
      if (*collate) return cmd_collate(*path, drop_missing);
      return cmd_profile(*path);
    }
    if (*simulate) return cmd_simulate(sim);
    if (*exp) {
      if (!exp_k->count()) xo.all = true;
      return cmd_export(xo);
    }
    if (*bench) return cmd_bench(bp, bs, bt, bbo, bcache, btrace);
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
  return kExitInput;
}

}  // namespace talus
