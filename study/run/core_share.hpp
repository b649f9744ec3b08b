// How a campaign's runs share its cores (docs/campaigns.md, "The queue's order and its cores"): the
// queue's CoreShare offers each running run its share, and each run's ThreadTrial takes an offer only if
// it pays: a second thread is slower than one on small columns and on cores that other work keeps busy.
#pragma once
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <string>

namespace talus {

// The cores of a queue: `jobs` x `threads`. While runs remain to start, every running run has `threads`
// of them; once none remains, the cores of the workers that have finished are shared among the running
// runs, which take them between two runs of steps (study/run/run_job.cpp: at a tick; the results are the same
// bits for any thread count, docs/performance.md). A run takes at most one thread per
// kGrainsPerThread mobile grains (below that, a second thread is slower than one: docs/performance.md,
// "Current figures", small scenes), and never fewer than `threads`.
class CoreShare {
 public:
  static constexpr int64_t kGrainsPerThread = 300;
  CoreShare(int jobs, int threads);
  void started(int slot, int64_t particles);  // a worker began a run
  void ended(int slot);                        // ... and ended it (finished, failed or stopped)
  void drained();                              // no run is left to start
  int threads_of(int slot);                    // the threads the worker's run may use now
  int cores() const { return cores_; }

 private:
  std::mutex m_;
  int cores_, threads_;
  bool drained_ = false;
  std::map<int, int64_t> running_;  // slot -> mobile grains of its run
};

// One run's use of an offer: a run on more threads than before must be at least kGain times as fast in
// steps per second of its phase, measured over at least kWindowS seconds and kWindowTicks ticks at each
// count, or it goes back to the count before and tries again only after kRetryS seconds. (The particle-
// steps per second of a run change slowly within a phase; a new phase starts a new measurement.)
class ThreadTrial {
 public:
  static constexpr double kGain = 1.1, kWindowS = 0.5, kRetryS = 60;
  static constexpr int kWindowTicks = 2;
  explicit ThreadTrial(int threads) : current_(threads) {}
  // At a tick: `t` seconds since the run started, `steps` of its phase `phase`, `offered` threads the
  // share offers now. The threads to run on from now on; why() says why they changed ("" if they did not).
  int at_tick(double t, uint64_t steps, int phase, int offered);
  const std::string& why() const { return why_; }

 private:
  void restart(double t, uint64_t steps, int phase);
  int current_, before_ = 0;
  bool trying_ = false;
  double rate_before_ = 0, retry_at_ = -std::numeric_limits<double>::infinity();
  double t0_ = 0;
  uint64_t s0_ = 0;
  int phase_ = -1, ticks_ = 0;
  std::string why_;
};

}  // namespace talus
