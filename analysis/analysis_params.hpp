// Parameters of the measurements (DESIGN §4), named like the engine's for YAML and --set.
#pragma once
#include <cstdint>
#include <vector>

#include "../engine/params.hpp"

namespace talus {

struct AnalysisParams {
  double displaced_ratio = 10.0;     // a particle counts in F(s) if it moved more than this * R0
  double sample_dt_tff = 0.05;       // linear sampling interval, in tau_ff
  double log_start_tff = 0.01;       // first logarithmic sample, in tau_ff
  int64_t samples_per_decade = 20;   // logarithmic sampling density
};

const std::vector<ParamField<AnalysisParams>>& analysis_param_table();

}  // namespace talus
