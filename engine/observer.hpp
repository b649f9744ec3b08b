// The hook through which analysis samples a collapse without the kernel knowing what it computes.
#pragma once
#include <cstdint>

namespace talus {

class Simulation;
enum class Outcome : uint8_t;

class Observer {
 public:
  virtual ~Observer() = default;
  // Collapse step (counted from release, step 0) at which to sample next; must be > `step`.
  virtual uint64_t next_sample(uint64_t step) const = 0;
  // Called at release (step 0), at every step returned by next_sample, and not otherwise.
  virtual void sample(const Simulation& sim) = 0;
  // Called once when the collapse ends (at rest, stable, max time, or failure).
  virtual void finish(const Simulation& sim, Outcome outcome) = 0;
};

}  // namespace talus
