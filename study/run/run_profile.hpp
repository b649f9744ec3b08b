// Where a run's wall time goes (docs/store.md, "profile/"): study/run/run_job.cpp switches a RunTimer from
// phase to phase (setup, the wait for a column another run settles, settling, release, the collapse,
// checkpoints, store writes), the analysis's
// samples are timed through an Observer and OutcomeProbe that wrap the recorder, and at the end the
// collapse is split at the time the stop rule's measured outcome last changed: the rest is its tail. Each
// phase keeps its wall seconds, its core-seconds (wall x threads: a run may change its thread count) and
// its particle-steps (mobile grains x steps), so its particle-steps/s can be printed (`talus profile`).
// The timer is saved in each checkpoint, so a resumed run's profile sums every start of the run, as wall_s does.
#pragma once
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/observer.hpp"
#include "engine/stop_rule.hpp"
#include "study/store/store.hpp"

namespace talus {

class RunTimer {
 public:
  enum Phase : int { Setup, Wait, Settle, Release, Collapse, Tail, Samples, Checkpoints, Store, Other, kPhases };
  static const char* name(Phase p);  // as in the run file: "setup", "wait", "settle", ...

  RunTimer(int64_t grains, int threads);

  // From now on the time goes to `p` (the time since the last switch to the phase before).
  void enter(Phase p);
  Phase phase() const { return phase_; }
  // The run steps on `threads` threads from now on.
  void set_threads(int threads);
  int threads_max() const { return threads_max_; }
  // `steps` steps of the stepping phase (Settle or Collapse) have been done in all: the Simulation's
  // steps() of the phase. begin_steps when the phase starts (a resumed phase starts past 0).
  void begin_steps(uint64_t steps) { mark_ = steps; }
  void count_steps(uint64_t steps);

  // enter(p) now, and back to the phase before at the end of the scope.
  class Scope {
   public:
    Scope(RunTimer& t, Phase p) : t_(t), back_(t.phase()) { t_.enter(p); }
    ~Scope() { t_.enter(back_); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
   private:
    RunTimer& t_;
    Phase back_;
  };

  // An observer (the recorder, the capture) as the engine should see it: its samples (and the stop rule's
  // measures) are timed as Samples, and each sample marks the collapse's time so far for the tail's
  // split. Owned here; it forwards every call unchanged.
  Observer* observe(Observer* inner);
  const OutcomeProbe* probe(const OutcomeProbe* inner);

  // Saved with a checkpoint; load() of bytes that are not a timer's leaves it as it is (false).
  std::string save();
  bool load(const std::string& bytes);

  // The profile of the run that ended with `result` (its series find the tail; a failed run has none).
  std::vector<PhaseTime> profile(const RunResult& result, const Params& p);

 private:
  friend class TimedObserver;
  friend class TimedProbe;
  struct Mark {                       // the collapse at one sample
    double t = 0;                     // its time [s]
    double wall = 0, core = 0;        // the collapse's wall and core seconds by then
    uint64_t steps = 0;               // its steps by then
  };
  void mark(double t, uint64_t steps);
  void close();  // the time since the last switch to the present phase

  using Clock = std::chrono::steady_clock;
  int64_t grains_;
  int threads_, threads_max_;
  Phase phase_ = Setup;
  Clock::time_point since_;
  uint64_t mark_ = 0;
  double wall_[kPhases] = {}, core_[kPhases] = {};
  uint64_t steps_[kPhases] = {};
  std::vector<Mark> marks_;
  std::vector<std::unique_ptr<Observer>> observers_;
  std::unique_ptr<OutcomeProbe> probe_;
};

// Where the outcome last changed, in the stop rule's terms (engine/stop_rule.cpp, within_tolerance):
// the index of the first sample from which every later one stays within the tolerances of the last one
// (the front within tol_eta L0, H within tol_height H0, Phi within tol_phi, the fragments within
// tol_fragments of the last count). 0 when it never moved; the series' size when it is empty.
std::size_t outcome_settled_from(const TimeSeries& s, const Params& p, double L0, double H0);

}  // namespace talus
