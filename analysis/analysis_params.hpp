// Parameters of the measurements (docs/measurements.md), named like the engine's for YAML and --set.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "../engine/params.hpp"

namespace talus {

struct AnalysisParams {
  double displaced_ratio = 10.0;     // a particle counts in F(s) if it moved more than this * R0
  double sample_dt_tff = 0.05;       // linear sampling interval, in tau_ff
  double log_start_tff = 0.01;       // first logarithmic sample, in tau_ff
  int64_t samples_per_decade = 20;   // logarithmic sampling density
  double contact_gap_ratio = 0.0;    // main mass: pairs with gap <= this * R0 count as contacts
                                     // (0 = docs/measurements.md, overlap >= 0; > 0 only to test the definition)

  // Returns "" when all parameters are in range, else the first violation (like Params::check).
  std::string check() const;
};

const std::vector<ParamField<AnalysisParams>>& analysis_param_table();
const ParamField<AnalysisParams>* find_analysis_param(const std::string& name);  // nullptr if unknown

}  // namespace talus
