#include "analysis/analysis_params.hpp"

#include <string>

namespace talus {

// ParamField<S>::check is defined inline in engine/params.hpp (check_param_value): the same rule
// for the analysis parameters as for the engine's.

const std::vector<ParamField<AnalysisParams>>& analysis_param_table() {
  using F = ParamField<AnalysisParams>;
  // name, integer, min, max, min_open, unit, description, get, set
  static const std::vector<F> table = {
      F{"displaced_ratio", false, 0, 1e6, false, "R0",
        "a particle counts in the grain-size curve F(s) and Phi if it moved more than this * R0 since release",
        [](const AnalysisParams& p) { return p.displaced_ratio; },
        [](AnalysisParams& p, double v) { p.displaced_ratio = v; }},
      F{"sample_dt_tff", false, 0, 1e4, true, "tau_ff", "interval of the linear samples of the time series",
        [](const AnalysisParams& p) { return p.sample_dt_tff; },
        [](AnalysisParams& p, double v) { p.sample_dt_tff = v; }},
      F{"log_start_tff", false, 0, 1e4, true, "tau_ff", "time of the first logarithmic sample",
        [](const AnalysisParams& p) { return p.log_start_tff; },
        [](AnalysisParams& p, double v) { p.log_start_tff = v; }},
      F{"samples_per_decade", true, 0, 1000, false, "1/decade",
        "logarithmic samples per decade of time (0: linear samples only)",
        [](const AnalysisParams& p) { return static_cast<double>(p.samples_per_decade); },
        [](AnalysisParams& p, double v) { p.samples_per_decade = static_cast<int64_t>(v); }},
      F{"contact_gap_ratio", false, 0, 10, false, "R0",
        "the main mass joins pairs with gap <= this * R0 (0: the strict contact, overlap >= 0; > 0 to test "
        "how the front depends on that definition)",
        [](const AnalysisParams& p) { return p.contact_gap_ratio; },
        [](AnalysisParams& p, double v) { p.contact_gap_ratio = v; }},
      F{"snapshot_every_tff", false, 0, 1e4, false, "tau_ff",
        "a snapshot of every grain (position, velocity, spin, radius, fragment, initial height, intact bonds) "
        "into the run file every this many tau_ff from release, and of the final state (0: none; output only, "
        "docs/store.md)",
        [](const AnalysisParams& p) { return p.snapshot_every_tff; },
        [](AnalysisParams& p, double v) { p.snapshot_every_tff = v; }},
      F{"snapshots", true, 0, 100000, false, "1",
        "or this many snapshots, evenly spread over the collapse whatever its length (0: none; not with "
        "snapshot_every_tff)",
        [](const AnalysisParams& p) { return static_cast<double>(p.snapshots); },
        [](AnalysisParams& p, double v) { p.snapshots = static_cast<int64_t>(v); }},
      F{"crack_dt_tff", false, 0, 1e4, false, "tau_ff",
        "record every broken bond (its two grains and when it broke, to within this many tau_ff) into the run "
        "file's crack record (0: none; output only)",
        [](const AnalysisParams& p) { return p.crack_dt_tff; },
        [](AnalysisParams& p, double v) { p.crack_dt_tff = v; }},
      F{"snapshot_fields", true, 0, double(kSnapshotAll), false, "-",
        "what each snapshot adds to the state: contacts (each grain's net contact force and its number of "
        "contacts), stress (its Love-Weber stress tensor xx, xz, zz, compression positive, its pressure and "
        "shear stress), all (both), or state (neither); evaluated from the state at the snapshot, changing "
        "nothing (docs/physics.md, \"Grain stress and contact forces\"; output only, needs snapshots)",
        [](const AnalysisParams& p) { return static_cast<double>(p.snapshot_fields); },
        [](AnalysisParams& p, double v) { p.snapshot_fields = static_cast<int64_t>(v); }},
  };
  return table;
}

const ParamField<AnalysisParams>* find_analysis_param(const std::string& name) {
  for (const auto& f : analysis_param_table())
    if (f.name == name) return &f;
  return nullptr;
}

const std::vector<std::string>* analysis_param_choices(const std::string& name) {
  static const std::vector<std::string> fields = {"state", "contacts", "stress", "all"};  // by kSnapshot* index
  return name == "snapshot_fields" ? &fields : nullptr;
}

bool is_output_param(const std::string& name) {
  return name == "snapshot_every_tff" || name == "snapshots" || name == "crack_dt_tff" || name == "snapshot_fields";
}

std::string AnalysisParams::check() const {
  for (const auto& f : analysis_param_table()) {
    const std::string why = f.check(f.get(*this));
    if (!why.empty()) return f.name + " " + why;
  }
  if (snapshot_every_tff > 0 && snapshots > 0)
    return "snapshots and snapshot_every_tff are both set: give the interval or the count, not both";
  if (snapshot_fields != kSnapshotState && snapshot_every_tff <= 0 && snapshots <= 0)
    return "snapshot_fields adds fields to the snapshots, but none are taken: set snapshots or snapshot_every_tff too";
  return "";
}

}  // namespace talus
