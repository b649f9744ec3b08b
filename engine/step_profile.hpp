// Instrumentation of the steps: where their time goes, per phase and per thread, and (on request) each
// thread's work and wait in each step. `talus bench` and the bench/ tools attach a StepProfile to the
// stepper (Stepper::set_profile); without one the stepper records nothing and reads no clock beyond the
// load balance's measure of its threads' speeds (with two threads or more). Nothing here changes a bit.
#pragma once
#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace talus {

// One thread's work in the phases of the step [s] (`talus bench` prints them): the first half kick of
// a run of steps (later ones are in the gather), the packing of the lines after a rebuild, the pair
// blocks with the thread's halo, the wait at the step's barrier, the gather with both half kicks; and
// the steps' overheads: the neighbour rebuilds with their barriers (as this thread saw them), and the
// new splits of the work every LoadBalance::kWindow steps with theirs.
struct alignas(64) PhaseTimes {  // a cache line each: the threads write their own
  double kick = 0, pack = 0, pairs = 0, wait = 0, gather = 0, rebuild = 0, split = 0;
  // Field by field, in one place: a phase added above is added and summed everywhere.
  template <class F>
  void each(const PhaseTimes& o, F&& f) {
    f(kick, o.kick), f(pack, o.pack), f(pairs, o.pairs), f(wait, o.wait), f(gather, o.gather);
    f(rebuild, o.rebuild), f(split, o.split);
  }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    each(o, [](double& a, double b) { a += b; });
    return *this;
  }
  double total() const {
    double sum = 0;
    PhaseTimes{}.each(*this, [&](double&, double b) { sum += b; });
    return sum;
  }
};

struct StepProfile {
  // Seconds since attached: the neighbour rebuilds; the rest of the runs of steps (pairs, gathers, waits,
  // splits) and the force evaluations at a phase's start; the first half kicks of the runs of steps (the
  // later ones are in the gathers, under force).
  double neighbour = 0, force = 0, integrate = 0;
  std::vector<PhaseTimes> thread;  // per thread (one entry on one thread)
  // With keep_log: each thread's work in each step [µs], without its wait (how much the slowest thread
  // of a step exceeds the others is what the step's barrier makes them wait), and its wait at the step's
  // split barrier [µs] (0 on one thread). Pushed together, one entry a step.
  bool keep_log = false;
  std::vector<std::vector<float>> step_work, step_wait;

  explicit StepProfile(bool keep_log = false) : keep_log(keep_log) {}
  // Before a run of `steps` steps on `threads` threads: an entry for each thread, and room in the logs
  // (they are pushed inside the parallel region, where an allocation's exception could not be passed on).
  void reserve(int threads, uint64_t steps);
  // Steps logged by every thread (a smaller OpenMP team than asked logs on its first thread only).
  std::size_t logged_steps() const;
};

// The statistics of a profile's per-step log that `talus bench` prints, over its logged_steps().
struct StepWorkStats {
  std::vector<double> median_us, p90_us;  // each thread's work a step: its median and 90th percentile
  // Two threads or more: the mean over the steps of the slowest thread's work minus the threads' mean
  // (the wait that the step's barrier costs on average, from the step-to-step scatter of their speeds);
  // and whether that scatter is shared or the threads' own: the correlation of threads 0 and 1's work
  // over the steps, and of their difference from one step to the next (both near 0: independent).
  double barrier_excess_us = 0, work_correlation = 0, difference_lag1 = 0;
};
StepWorkStats step_work_stats(const StepProfile& profile);

// One thread's clock over a run of steps (engine/stepper.cpp). Each lap gives the time since the last
// to one phase of the step: work (what the load balance reads of the thread's speed), the wait at the
// split barrier, another phase (a rebuild, a new split), or none (skip). Off, it reads no clock.
class PhaseClock {
 public:
  explicit PhaseClock(bool on) : on_(on), last_(on ? omp_get_wtime() : 0.0) {}
  void work(double PhaseTimes::*phase) { work_ += lap(phase); }
  void wait() { wait_ += lap(&PhaseTimes::wait); }
  void spent(double PhaseTimes::*phase) { lap(phase); }
  void skip() {
    if (on_) last_ = omp_get_wtime();
  }
  // The work and the wait since they were last taken.
  double take_work() { return take(work_); }
  double take_wait() { return take(wait_); }
  const PhaseTimes& times() const { return times_; }

 private:
  double lap(double PhaseTimes::*phase) {
    if (!on_) return 0.0;
    const double now = omp_get_wtime(), d = now - last_;
    last_ = now;
    times_.*phase += d;
    return d;
  }
  static double take(double& v) {
    const double t = v;
    v = 0;
    return t;
  }
  bool on_;
  double last_;
  double work_ = 0, wait_ = 0;
  PhaseTimes times_;
};

}  // namespace talus
