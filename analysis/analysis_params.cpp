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
  };
  return table;
}

const ParamField<AnalysisParams>* find_analysis_param(const std::string& name) {
  for (const auto& f : analysis_param_table())
    if (f.name == name) return &f;
  return nullptr;
}

std::string AnalysisParams::check() const {
  for (const auto& f : analysis_param_table()) {
    const std::string why = f.check(f.get(*this));
    if (!why.empty()) return f.name + " " + why;
  }
  return "";
}

}  // namespace talus
