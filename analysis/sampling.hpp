// When the recorder samples a collapse, in collapse steps (step 0 = release, which the engine
// always samples). Two families of sample times, merged into one increasing schedule:
//   logarithmic  t_k = log_start_tff * 10^(k / samples_per_decade) * tau_ff,  k = 0, 1, 2, ...
//                (resolves the first instants of the failure and the static period of strong columns)
//   linear       t_j = j * sample_dt_tff * tau_ff,                            j = 1, 2, 3, ...
//                (keeps a steady record of the long spreading and settling phase)
// A time t falls on step max(1, round(t / dt)). Samples of both families that fall on one step are
// one sample. The schedule is a pure function of (parameters, dt, tau_ff): a resumed run sees the same.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/analysis_params.hpp"

namespace talus {

class SampleSchedule {
 public:
  SampleSchedule() = default;
  // dt [s] and tau_ff [s] must be > 0; samples_per_decade == 0 switches the logarithmic family off.
  SampleSchedule(const AnalysisParams& params, double dt, double tau_ff);

  // The first step of the schedule strictly after `step` (UINT64_MAX if there is none).
  uint64_t next_after(uint64_t step) const;
  // All steps of the schedule in (0, last], ascending (tests, documentation).
  std::vector<uint64_t> steps_until(uint64_t last) const;

  uint64_t log_step(uint64_t k) const;     // step of the k-th logarithmic time
  uint64_t linear_step(uint64_t j) const;  // step of the j-th linear time (j >= 1)

 private:
  uint64_t step_of(double t) const;
  uint64_t next_log_after(uint64_t step) const;
  uint64_t next_linear_after(uint64_t step) const;
  double dt_ = 0;
  double log_start_ = 0;   // [s]
  double per_decade_ = 0;  // 0: no logarithmic samples
  double linear_dt_ = 0;   // [s]
};

}  // namespace talus
