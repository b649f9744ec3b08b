// Where the time of the steps goes (engine/stepper.cpp measures it; `talus bench` prints it).
#pragma once
#include <vector>

namespace talus {

// One thread's work in the phases of the step [s] (`talus bench` prints them): the first half kick of
// a run of steps (later ones are in the gather), the packing of the lines after a rebuild, the pair
// blocks with the thread's halo, the wait at the step's barrier, the gather with both half kicks; and
// the steps' overheads: the neighbour rebuilds with their barriers (as this thread saw them), and the
// new splits of the work every LoadBalance::kWindow steps with theirs.
struct alignas(64) PhaseTimes {  // a cache line each: the threads write their own
  double kick = 0, pack = 0, pairs = 0, wait = 0, gather = 0, rebuild = 0, split = 0;
  // Field by field, in one place: a phase added above is added, subtracted and summed everywhere.
  template <class F>
  void each(const PhaseTimes& o, F&& f) {
    f(kick, o.kick), f(pack, o.pack), f(pairs, o.pairs), f(wait, o.wait), f(gather, o.gather);
    f(rebuild, o.rebuild), f(split, o.split);
  }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    each(o, [](double& a, double b) { a += b; });
    return *this;
  }
  PhaseTimes operator-(const PhaseTimes& o) const {
    PhaseTimes d = *this;
    d.each(o, [](double& a, double b) { a -= b; });
    return d;
  }
  double total() const {
    double sum = 0;
    PhaseTimes{}.each(*this, [&](double&, double b) { sum += b; });
    return sum;
  }
};

struct Timers {  // seconds spent in each part of the step, since construction or load
  double neighbour = 0, force = 0, integrate = 0, other = 0;
  std::vector<PhaseTimes> thread;  // per thread (one entry on one thread)
  // With keep_step_work (Simulation::keep_step_work, for `talus bench`): each thread's work in each step
  // [µs], without its wait; how much the slowest thread of a step exceeds the others is what the step's
  // barrier makes them wait. And its wait at the step's split barrier [µs] (0 on one thread).
  bool keep_step_work = false;
  std::vector<std::vector<float>> step_work, step_wait;
};

}  // namespace talus
