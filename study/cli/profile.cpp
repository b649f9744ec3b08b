// `talus profile FILE`: the phases of a run file (run/run_profile.hpp), or summed over a store's runs, as a table.
#include "study/cli/profile.hpp"

#include <cstdio>
#include <filesystem>
#include <map>

#include "study/cli/exit_codes.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/store.hpp"

namespace talus {

using namespace cli;

namespace {
void print_table(const std::vector<PhaseTime>& phases, int runs) {
  double wall = 0, core = 0;
  for (const auto& p : phases) wall += p.wall_s, core += p.core_s;
  std::printf("%-12s %10s %7s %10s %12s %14s %14s\n", "phase", "wall s", "share", "core s", "particle-steps",
              "p-steps/s", "p-steps/core-s");
  for (const auto& p : phases) {
    const bool stepping = p.particle_steps > 0;
    char rate[32] = "-", per_core[32] = "-";
    if (stepping && p.wall_s > 0) std::snprintf(rate, sizeof rate, "%.3g", p.particle_steps / p.wall_s);
    if (stepping && p.core_s > 0) std::snprintf(per_core, sizeof per_core, "%.3g", p.particle_steps / p.core_s);
    std::printf("%-12s %10.2f %6.1f%% %10.2f %12.4g %14s %14s\n", p.phase.c_str(), p.wall_s,
                wall > 0 ? 100.0 * p.wall_s / wall : 0.0, p.core_s, p.particle_steps, rate, per_core);
  }
  std::printf("%-12s %10.2f %7s %10.2f   (%d run%s)\n", "total", wall, "", core, runs, runs == 1 ? "" : "s");
}
}  // namespace

int cmd_profile(const std::string& path) {
  // A run file, or a store: then its run files (<store>.d/runs/), which hold the profiles.
  std::vector<std::string> files = {path};
  const StorePaths paths = StorePaths::of(path);
  std::string why;
  if (!try_read_run_file(path, false, &why) && std::filesystem::is_directory(paths.runs)) {
    files.clear();
    for (const auto& f : list_files(paths.runs, ".h5")) files.push_back(paths.runs + "/" + f);
  }
  std::map<std::string, PhaseTime> sum;
  std::vector<std::string> order;
  int runs = 0, without = 0;
  for (const auto& f : files) {
    auto rec = try_read_run_file(f, false, &why);
    if (!rec) {
      if (f == path) {
        error(f + ": " + why + "; give a run file (talus simulate --out, or <store>.d/runs/<run_id>.h5) or a store");
        return kExitInput;
      }
      continue;
    }
    if (rec->profile.empty()) {
      ++without;
      continue;
    }
    ++runs;
    if (f == path)
      std::printf("run %s (N %lld, a %g, bo %g): %s, %s, %.1f s, %d thread(s) at most\n", rec->run_id.c_str(),
                  (long long)rec->engine.particles, rec->engine.a, rec->engine.bo, status_word(rec->status),
                  rec->result.ended_by.empty() ? rec->result.outcome.c_str() : rec->result.ended_by.c_str(),
                  rec->wall_s, rec->threads);
    for (const auto& p : rec->profile) {
      auto [it, fresh] = sum.try_emplace(p.phase, PhaseTime{p.phase});
      if (fresh) order.push_back(p.phase);
      it->second.wall_s += p.wall_s, it->second.core_s += p.core_s, it->second.particle_steps += p.particle_steps;
    }
  }
  if (files.empty() || files[0] != path) std::printf("store %s: the phases of its %d run(s), summed\n", path.c_str(), runs);
  if (runs == 0) {
    std::printf("no run with a profile%s (run files written before the profile have none)\n",
                without ? "" : " yet");
    return kExitOk;
  }
  std::vector<PhaseTime> phases;
  for (const auto& name : order) phases.push_back(sum[name]);
  print_table(phases, runs);
  if (without) std::printf("(%d run file(s) without a profile left out)\n", without);
  return kExitOk;
}

}  // namespace talus
