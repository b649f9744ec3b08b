#include "analysis/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace talus {

namespace {
constexpr uint64_t kNever = std::numeric_limits<uint64_t>::max();
}

SampleSchedule::SampleSchedule(const AnalysisParams& params, double dt, double tau_ff) {
  if (!(dt > 0) || !(tau_ff > 0)) throw std::invalid_argument("SampleSchedule: dt and tau_ff must be > 0");
  if (!(params.sample_dt_tff > 0)) throw std::invalid_argument("SampleSchedule: sample_dt_tff must be > 0");
  if (params.samples_per_decade < 0) throw std::invalid_argument("SampleSchedule: samples_per_decade must be >= 0");
  if (params.samples_per_decade > 0 && !(params.log_start_tff > 0))
    throw std::invalid_argument("SampleSchedule: log_start_tff must be > 0");
  dt_ = dt;
  log_start_ = params.log_start_tff * tau_ff;
  per_decade_ = static_cast<double>(params.samples_per_decade);
  linear_dt_ = params.sample_dt_tff * tau_ff;
}

uint64_t SampleSchedule::step_of(double t) const {
  const double steps = t / dt_;
  if (!(steps < 1e18)) return kNever;  // beyond any run (and beyond what llround can hold)
  return std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(steps)));
}

uint64_t SampleSchedule::log_step(uint64_t k) const {
  if (per_decade_ == 0) return kNever;
  return step_of(log_start_ * std::pow(10.0, static_cast<double>(k) / per_decade_));
}

uint64_t SampleSchedule::linear_step(uint64_t j) const {
  return step_of(static_cast<double>(j) * linear_dt_);
}

// Both families are non-decreasing in their index, so the wanted index is the first whose step
// exceeds `step`: guess it from the closed form, then walk back and forth to the exact one (the
// walk makes the answer independent of rounding in the guess).
uint64_t SampleSchedule::next_log_after(uint64_t step) const {
  if (per_decade_ == 0) return kNever;
  const double guess = std::floor(per_decade_ * std::log10((static_cast<double>(step) + 1) * dt_ / log_start_));
  uint64_t k = guess > 0 ? static_cast<uint64_t>(guess) : 0;
  while (k > 0 && log_step(k - 1) > step) --k;
  while (log_step(k) <= step) ++k;
  return log_step(k);
}

uint64_t SampleSchedule::next_linear_after(uint64_t step) const {
  const double guess = std::floor(static_cast<double>(step) * dt_ / linear_dt_);
  uint64_t j = guess > 1 ? static_cast<uint64_t>(guess) : 1;
  while (j > 1 && linear_step(j - 1) > step) --j;
  while (linear_step(j) <= step) ++j;
  return linear_step(j);
}

uint64_t SampleSchedule::next_after(uint64_t step) const {
  if (dt_ == 0) throw std::logic_error("SampleSchedule: used before being given dt and tau_ff");
  if (step == kNever) return kNever;
  return std::min(next_log_after(step), next_linear_after(step));
}

std::vector<uint64_t> SampleSchedule::steps_until(uint64_t last) const {
  std::vector<uint64_t> out;
  for (uint64_t s = next_after(0); s <= last && s != kNever; s = next_after(s)) out.push_back(s);
  return out;
}

}  // namespace talus
