// How the threads share the loops of a step. Each thread takes a contiguous range of each loop
// (pair blocks, particles) in proportion to its share; the shares follow the speeds the threads were
// measured at, so that a thread on a slower core gets less (this VM's two vCPUs differ by up to 1.4x).
// The results never depend on the shares: every loop it splits gives the same bits for any split
// (per-block sums, per-particle gathers), so balancing changes the speed, not the numbers.
#pragma once
#include <cmath>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace talus {

class LoadBalance {
 public:
  explicit LoadBalance(int threads = 1) { reset(threads); }

  void reset(int threads) {
    share_.assign(threads, 1.0 / threads);
    busy_.assign(threads, 0.0);
    size_scratch();
    pinned_ = false;
  }
  int threads() const { return static_cast<int>(share_.size()); }
  double share(int t) const { return share_[t]; }

  // Thread t's range of a loop of `count` items: [begin(t), begin(t + 1)); the ranges cover the loop.
  std::size_t begin(int t, std::size_t count) const {
    if (t >= threads()) return count;
    double cum = 0;
    for (int u = 0; u < t; ++u) cum += share_[u];
    const auto b = static_cast<std::size_t>(std::llround(cum * static_cast<double>(count)));
    return t == 0 ? 0 : (b < count ? b : count);
  }

  // Fixes the shares and stops them following the speeds (tests: a given split, whatever the cores do).
  void pin(const std::vector<double>& shares) {
    share_ = shares;
    busy_.assign(shares.size(), 0.0);
    size_scratch();
    pinned_ = true;
  }

  // Thread t spent `seconds` of work (not of waiting) on its ranges; each thread writes its own slot.
  void note(int t, double seconds) { busy_[t] += seconds; }

  static constexpr int kWindow = 100;  // steps between updates (docs/performance.md, session 8)

  // The end of a window, by one thread: each thread's speed is its share over its busy time since the
  // last update; the shares move halfway to the ones that would have equalised the busy times (halfway:
  // one noisy window does not swing them). The stepping loop calls it every kWindow steps, counted by the
  // step number, so that every thread knows when it comes without reading state another thread writes.
  // It allocates nothing (its working arrays are sized with the shares): it runs inside the stepping
  // loop's parallel region, which an exception could not leave.
  void update() {
    if (pinned_) return;
    std::vector<double>& speed = speed_;
    for (std::size_t t = 0; t < share_.size(); ++t) {
      if (!(busy_[t] > 0.0)) return reset_window();
      speed[t] = share_[t] / busy_[t];
    }
    // Bounded: every thread keeps at least a quarter of an equal share, whatever one window measured;
    // the others share the rest in proportion to their speeds (clamping one can push another under
    // the floor, so repeat until none moves: at most once per thread).
    const std::size_t nt = share_.size();
    const double floor = 0.25 / static_cast<double>(nt);
    std::vector<uint8_t>& clamp = clamp_;
    std::vector<double>& target = target_;
    std::fill(clamp.begin(), clamp.end(), 0);
    for (std::size_t round = 0; round <= nt; ++round) {
      double clamped = 0, free_speed = 0;
      for (std::size_t t = 0; t < nt; ++t) {
        if (clamp[t])
          clamped += floor;
        else
          free_speed += speed[t];
      }
      bool changed = false;
      for (std::size_t t = 0; t < nt; ++t) {
        target[t] = clamp[t] ? floor : (1.0 - clamped) * speed[t] / free_speed;
        if (!clamp[t] && target[t] < floor) clamp[t] = 1, changed = true;
      }
      if (!changed) break;
    }
    for (std::size_t t = 0; t < nt; ++t) share_[t] = 0.5 * (share_[t] + target[t]);
    reset_window();
  }

 private:
  void reset_window() {
    for (double& b : busy_) b = 0.0;
  }
  void size_scratch() {
    speed_.assign(share_.size(), 0.0), target_.assign(share_.size(), 0.0), clamp_.assign(share_.size(), 0);
  }
  std::vector<double> share_, busy_;
  std::vector<double> speed_, target_;  // update()'s working arrays
  std::vector<uint8_t> clamp_;
  bool pinned_ = false;
};

}  // namespace talus
