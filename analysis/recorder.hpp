// The observer that measures a collapse while the engine runs it (docs/measurements.md): it samples the time
// series on the schedule of sampling.hpp, remembers where every particle was at release, and at
// the end measures the deposit into a RunResult. Its whole state can be saved with a checkpoint
// and restored, so that a resumed run yields a bitwise identical RunResult.
#pragma once
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "analysis/run_result.hpp"
#include "analysis/sampling.hpp"
#include "analysis/fragments.hpp"
#include "engine/observer.hpp"
#include "engine/stop_rule.hpp"

namespace talus {

class CollapseRecorder : public Observer, public OutcomeProbe {
 public:
  explicit CollapseRecorder(const AnalysisParams& params);

  // Observer. next_sample needs dt and tau_ff, which it takes from the Simulation at the first
  // sample() (the engine samples step 0 before asking); before that it answers step + 1
  // (1 at release).
  uint64_t next_sample(uint64_t step) const override;
  // Appends one sample (t, front, eps, energies, bonds, fragments). At step 0 it also records the
  // release position of every mobile particle by its permanent id. Throws std::logic_error if the
  // first sample it sees is not step 0 (attach it before release, or load() its saved state).
  void sample(const Simulation& sim) override;
  // Takes a last sample of the final state (unless the last sample was this step) and measures
  // the deposit, grain-size curve, Phi, eta, H_inf, eps_inf and the energy closure.
  void finish(const Simulation& sim, Outcome outcome) override;

  // OutcomeProbe: the stop rule's measures of the present state, by the deposit's definitions (the
  // front of the main mass, H, Phi of the grains displaced so far, the displaced volume, the fragments).
  // Needs the release positions: valid from the first sample on.
  OutcomeMeasures measure(const Simulation& sim) const override;

  bool finished() const { return finished_; }
  const TimeSeries& series() const { return series_; }
  // The run's result; throws std::logic_error before finish().
  RunResult result() const;

  // Binary, bitwise state (host-endian, like the engine's checkpoint). load() throws
  // std::runtime_error on a truncated or foreign stream, or if the saved AnalysisParams differ
  // from this recorder's.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  struct StateMeasures {
    OutcomeMeasures m;
    FragmentStats stats;
  };
  StateMeasures measure_state(const Simulation& sim) const;
  struct LastMeasured {  // the measures of the last sample, for measure() at the same step
    const Simulation* sim = nullptr;
    uint64_t step = 0;
    OutcomeMeasures m;
  } last_measured_;
  void append_sample(const Simulation& sim);
  void measure_deposit(const Simulation& sim);

  AnalysisParams params_;
  bool scheduled_ = false;         // dt_ and tau_ff_ known, schedule_ built
  double dt_ = 0, tau_ff_ = 0;     // [s]
  SampleSchedule schedule_;        // a function of (params_, dt_, tau_ff_): rebuilt on load
  bool released_ = false;          // release positions recorded
  std::vector<double> release_x_;  // by permanent id; NaN for ids that were not mobile at release
  std::vector<double> release_z_;
  uint64_t last_step_ = 0;         // step of the last sample
  TimeSeries series_;
  bool finished_ = false;
  RunResult result_;
};

}  // namespace talus
