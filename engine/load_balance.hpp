// How the threads share the loops of a step. Each thread takes a contiguous range of each loop
// (pair blocks, particles) in proportion to its share; the shares follow the speeds the threads were
// measured at, so that a thread on a slower core gets less (this VM's two vCPUs differ by up to 1.4x).
// The results never depend on the shares: every loop it splits gives the same bits for any split
// (per-block sums, per-particle gathers), so balancing changes the speed, not the numbers.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus {

class LoadBalance {
 public:
  static constexpr int kWindow = 100;       // steps between updates (docs/performance.md, "Load balance")
  static constexpr double kClip = 2.0;      // a step counts at most this many median steps (same page)
  static constexpr double kGainFloor = 0.25;  // the least weight of a new window (same page)

  explicit LoadBalance(int threads = 1) { reset(threads); }

  void reset(int threads) {
    share_.assign(threads, 1.0 / threads);
    worked_.assign(threads, 0.0);
    win_.assign(threads, Window{});
    size_scratch();
    steps_seen_ = 0;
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

  // The fraction of the pairs each thread was given from the shares (the stepper splits whole blocks of
  // pairs, so a share of 0.46 of ten blocks is five: half the work). The speeds are read from these, not
  // from the shares: read from the shares, a thread given more than its share would read slow, its share
  // would fall further, and past a block's edge swing back (docs/performance.md, "Load balance"). Each step's
  // note takes the fraction of its moment, so a window split anew by a rebuild is read by its steps' mean.
  // A thread given nothing (or never told) has no speed to read, and the window leaves the shares as they
  // are. Allocates nothing: the stepper sets them at every split, inside its parallel region.
  void worked(int t, double fraction) { worked_[t] = fraction; }
  double worked(int t) const { return worked_[t]; }

  // The present window's notes dropped (a run of steps on a smaller team than asked took none, and the
  // window ends it crossed went by without an update).
  void drop_window() { reset_window(); }

  // Fixes the shares and stops them following the speeds (tests: a given split, whatever the cores do).
  void pin(const std::vector<double>& shares) {
    if (shares.size() != share_.size())
      throw std::invalid_argument("LoadBalance::pin: one share per thread (" + std::to_string(share_.size()) + ")");
    share_ = shares;
    worked_.assign(shares.size(), 0.0);
    win_.assign(shares.size(), Window{});
    size_scratch();
    pinned_ = true;
  }

  // Thread t spent `seconds` of work (not of waiting) on its ranges in one step; each thread writes its
  // own window (a cache line apart from the others': the notes come every step). One note a step, and an
  // update at every window's end (engine/stepper.cpp), keep a window within its room; a caller that broke
  // that would have its extra notes summed into the last step, not written past the end.
  void note(int t, double seconds) {
    Window& w = win_[t];
    if (w.count < kWindow)
      w.step[w.count++] = seconds, w.worked += worked_[t];
    else
      w.step[kWindow - 1] += seconds;
  }

  // The end of a window, by one thread. Each thread's busy time is the sum of its steps, each counted at
  // most kClip times the window's median step: a stall of the host (one step of milliseconds, now and
  // then on either vCPU) says nothing about the next window, and read in full as a slow thread it would
  // move work to the other, which would then wait in turn (docs/performance.md, "Load balance"); a rebuild's step
  // (~1.5 median steps) and the host's short slices (~1.3) still count in full. Each thread's speed is the
  // fraction of the work it was given (worked(), its steps' mean) over that time; the target shares would
  // have equalised the busy times. The shares move toward
  // the target as a running mean over the steps seen since the reset (the first window sets them at once),
  // but by at least kGainFloor, so that they follow a change of the vCPUs' speeds within ~8 windows. The
  // stepper calls it at each window's end, counted by the step number (so that every thread knows when
  // it comes without reading state another thread writes), in its loop or, for a window that ended with
  // the last run of steps, before the next one. A window with no notes leaves the shares as they are.
  // Pinned shares stay, and their windows are emptied. It allocates nothing (its working arrays
  // are sized with the shares): it runs inside the stepping loop's parallel region, which an exception
  // could not leave.
  void update() {
    if (pinned_) return reset_window();
    const std::size_t nt = share_.size();
    std::vector<double>& speed = speed_;
    int steps = 0;
    for (std::size_t t = 0; t < nt; ++t) {
      const Window& w = win_[t];
      const double busy = clipped_busy(w);
      if (!(busy > 0.0) || !(w.worked > 0.0)) return reset_window();  // nothing done, or nothing to read it by
      speed[t] = w.worked / w.count / busy;
      steps = std::max(steps, w.count);
    }
    // Bounded: every thread keeps at least a quarter of an equal share, whatever one window measured;
    // the others share the rest in proportion to their speeds (clamping one can push another under
    // the floor, so repeat until none moves: at most once per thread).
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
    const double gain = std::max(kGainFloor, double(steps) / double(steps_seen_ + steps));
    for (std::size_t t = 0; t < nt; ++t) share_[t] += gain * (target[t] - share_[t]);
    steps_seen_ += steps;
    reset_window();
  }

 private:
  struct alignas(64) Window {
    int count = 0;
    double worked = 0;  // the sum over its notes of the thread's fraction of the pairs
    std::array<double, kWindow> step{};  // the seconds of each step of the window
  };

  double clipped_busy(const Window& w) {
    if (w.count == 0) return 0.0;
    std::copy(w.step.begin(), w.step.begin() + w.count, sorted_.begin());
    std::nth_element(sorted_.begin(), sorted_.begin() + w.count / 2, sorted_.begin() + w.count);
    const double cap = kClip * sorted_[w.count / 2];
    double busy = 0;
    for (int i = 0; i < w.count; ++i) busy += std::min(w.step[i], cap);
    return busy;
  }
  void reset_window() {
    for (Window& w : win_) w.count = 0, w.worked = 0;
  }
  void size_scratch() {
    speed_.assign(share_.size(), 0.0), target_.assign(share_.size(), 0.0), clamp_.assign(share_.size(), 0);
  }
  std::vector<double> share_;
  std::vector<double> worked_;  // the fractions of the last split (worked())
  std::vector<Window> win_;
  int64_t steps_seen_ = 0;  // steps of the windows since the reset: the running mean's weight
  std::vector<double> speed_, target_;  // update()'s working arrays
  std::vector<uint8_t> clamp_;
  std::array<double, kWindow> sorted_{};
  bool pinned_ = false;
};

}  // namespace talus
