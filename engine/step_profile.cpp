#include "step_profile.hpp"

#include <algorithm>
#include <cmath>

namespace talus {

void StepProfile::reserve(int threads, uint64_t steps) {
  const auto n = static_cast<std::size_t>(threads);
  if (thread.size() < n) thread.resize(n);
  if (!keep_log) return;
  for (auto* log : {&step_work, &step_wait}) {
    if (log->size() < n) log->resize(n);
    for (std::vector<float>& v : *log)
      if (v.capacity() < v.size() + steps) v.reserve(std::max(2 * v.capacity(), v.size() + steps));
  }
}

std::size_t StepProfile::logged_steps() const {
  if (step_work.empty()) return 0;
  std::size_t kept = step_work[0].size();
  for (const auto& w : step_work) kept = std::min(kept, w.size());
  return kept;
}

namespace {
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n < 2) return 0;
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= double(n), mb /= double(n);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0;
}
}  // namespace

StepWorkStats step_work_stats(const StepProfile& profile) {
  StepWorkStats r;
  const std::vector<std::vector<float>>& work = profile.step_work;
  const std::size_t kept = profile.logged_steps();
  for (const auto& w : work) {
    std::vector<float> sorted(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(kept));
    std::sort(sorted.begin(), sorted.end());
    r.median_us.push_back(kept ? sorted[kept / 2] : 0.0);
    r.p90_us.push_back(kept ? sorted[std::min(kept - 1, kept * 9 / 10)] : 0.0);
  }
  if (work.size() > 1 && kept > 0) {
    double excess = 0;
    for (std::size_t s = 0; s < kept; ++s) {
      double most = 0, sum = 0;
      for (const auto& w : work) most = std::max(most, double(w[s])), sum += w[s];
      excess += most - sum / double(work.size());
    }
    r.barrier_excess_us = excess / double(kept);
    std::vector<double> w0(work[0].begin(), work[0].begin() + static_cast<std::ptrdiff_t>(kept));
    std::vector<double> w1(work[1].begin(), work[1].begin() + static_cast<std::ptrdiff_t>(kept));
    r.work_correlation = correlation(w0, w1);
    std::vector<double> d(kept);
    for (std::size_t s = 0; s < kept; ++s) d[s] = w0[s] - w1[s];
    r.difference_lag1 =
        correlation(std::vector<double>(d.begin(), d.end() - 1), std::vector<double>(d.begin() + 1, d.end()));
  }
  return r;
}

}  // namespace talus
