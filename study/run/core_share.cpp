#include "study/run/core_share.hpp"

#include <algorithm>
#include <cstdio>

namespace talus {

CoreShare::CoreShare(int jobs, int threads)
    : cores_(std::max(1, jobs) * std::max(1, threads)), threads_(std::max(1, threads)) {}

void CoreShare::started(int slot, int64_t particles) {
  std::lock_guard<std::mutex> lock(m_);
  running_[slot] = particles;
}
void CoreShare::ended(int slot) {
  std::lock_guard<std::mutex> lock(m_);
  running_.erase(slot);
}
void CoreShare::drained() {
  std::lock_guard<std::mutex> lock(m_);
  drained_ = true;
}

int CoreShare::threads_of(int slot) {
  std::lock_guard<std::mutex> lock(m_);
  if (!drained_ || !running_.count(slot)) return threads_;
  // The cores, dealt one at a time to the run with the fewest threads that can use one more (ties: the
  // most grains, then the lowest slot): a deal that depends only on who runs, so every worker reads the
  // same one.
  std::map<int, int> got;
  int left = cores_;
  for (const auto& [s, n] : running_) got[s] = threads_, left -= threads_;
  while (left > 0) {
    int best = -1;
    for (const auto& [s, n] : running_) {
      if (got[s] + 1 > std::max<int64_t>(threads_, n / kGrainsPerThread)) continue;
      if (best < 0 || got[s] < got[best] || (got[s] == got[best] && n > running_[best])) best = s;
    }
    if (best < 0) break;
    ++got[best], --left;
  }
  return got[slot];
}

void ThreadTrial::restart(double t, uint64_t steps, int phase) {
  t0_ = t, s0_ = steps, phase_ = phase, ticks_ = 0;
}

int ThreadTrial::at_tick(double t, uint64_t steps, int phase, int offered) {
  why_.clear();
  if (phase != phase_ || steps < s0_) {  // a new phase: measure afresh (a trial goes on, measured again)
    restart(t, steps, phase);
    return current_;
  }
  ++ticks_;
  const bool measured = ticks_ >= kWindowTicks && t - t0_ >= kWindowS;
  const double rate = measured ? double(steps - s0_) / (t - t0_) : 0.0;
  char buf[160];
  if (trying_) {
    if (!measured) return current_;
    trying_ = false;
    if (rate < kGain * rate_before_) {
      std::snprintf(buf, sizeof buf, "back on %d thread(s): %d were not faster (%.3g against %.3g steps/s)", before_,
                    current_, rate, rate_before_);
      why_ = buf;
      current_ = before_;
      retry_at_ = t + kRetryS;
    }
    restart(t, steps, phase);
    return current_;
  }
  if (offered < current_) {  // (the share gives back fewer only if the campaign's cores shrank)
    current_ = std::max(1, offered);
    why_ = "now on " + std::to_string(current_) + " thread(s)";
    restart(t, steps, phase);
    return current_;
  }
  if (offered > current_ && measured && t >= retry_at_) {
    before_ = current_, rate_before_ = rate, trying_ = true;
    current_ = offered;
    why_ = "now on " + std::to_string(current_) + " thread(s) (the cores of finished runs)";
    restart(t, steps, phase);
  }
  return current_;
}

}  // namespace talus
