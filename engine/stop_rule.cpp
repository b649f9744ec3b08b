#include "stop_rule.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "binary_io.hpp"
#include "params.hpp"

namespace talus {

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::None: return "";
    case StopReason::Rest: return "rest";
    case StopReason::Settled: return "settled";
    case StopReason::Standing: return "standing";
    case StopReason::Hold: return "hold";
    case StopReason::MaxTime: return "max_time";
  }
  return "";
}

StopRule::StopRule(const Params& p, double tau_ff, double L0, double H0)
    : tau_(tau_ff), L0_(L0), H0_(H0),
      v_rest_(p.rest_velocity * std::sqrt(p.gravity * p.radius)), quiet_tff_(p.quiet_tff),
      settle_tff_(p.settle_window_tff), stand_tff_(p.stand_window_tff), max_tff_(p.max_tff), hold_tff_(p.hold_tff),
      tol_(OutcomeTolerances::of(p)), stable_fraction_(p.stable_fraction),
      // Only a law without static friction creeps: under the spring a column that stands may still ring
      // (elastic oscillation about rest, a tall column's corner by more than tol_creep R0), and reading that
      // as creep would end the default model's standing columns later than the stop rule always has.
      creep_limit_(p.tangential_law == kSpringLaw ? std::numeric_limits<double>::infinity()
                                                  : p.tol_creep * p.radius) {}

double StopRule::creep(const Check& then, const Check& now) const {
  const int n = std::min<int>(kCornerGrains, static_cast<int>(corner_.size()));
  if (n == 0) return 0.0;
  std::array<double, kCornerGrains> d{};
  for (int k = 0; k < n; ++k) {
    d[k] = std::hypot(now.cx[k] - then.cx[k], now.cz[k] - then.cz[k]);
    if (std::isnan(d[k])) return 0.0;  // a check from before the measure (a resumed older checkpoint)
  }
  for (int k = 1; k < n; ++k)  // (seven values: an insertion sort)
    for (int j = k; j > 0 && d[j - 1] > d[j]; --j) std::swap(d[j - 1], d[j]);
  return d[n / 2];
}

// Two checks' outcomes agree within the tolerances. Phi is NaN while nothing is displaced: NaN and NaN
// agree, NaN and a number do not.
OutcomeTolerances OutcomeTolerances::of(const Params& p) {
  return {p.tol_eta, p.tol_height, p.tol_phi, p.tol_fragments};
}

bool OutcomeTolerances::agree(const OutcomeMeasures& a, const OutcomeMeasures& b, double L0, double H0) const {
  if (L0 > 0 && std::abs(a.front - b.front) > eta * L0) return false;
  if (H0 > 0 && std::abs(a.height - b.height) > height * H0) return false;
  if (std::isnan(a.phi) != std::isnan(b.phi)) return false;
  if (!std::isnan(a.phi) && std::abs(a.phi - b.phi) > phi) return false;
  const double nf = std::max<double>(1.0, double(b.fragments));
  if (std::abs(double(a.fragments - b.fragments)) > fragments * nf) return false;
  return true;
}

bool StopRule::within_tolerance(const Check& then, const Check& now) const {
  return tol_.agree(then.m, now.m, L0_, H0_);
}

// Over the last `window` seconds (the history must reach back that far): every check within tolerance
// of now, and for a standing column, no bond broken and, over the window's second half, the corner within
// the creep limit of now (a drift, not the column's settling in its first moments after the last break:
// docs/stop_rule.md, "Creep").
bool StopRule::window_holds(double window, bool standing, const Check& now) const {
  if (window_.empty() || now.t - window_.front().t < window * (1 - 1e-9)) return false;
  const double from = now.t - window * (1 + 1e-9), half = now.t - 0.5 * window * (1 + 1e-9);
  for (auto it = window_.rbegin(); it != window_.rend() && it->t >= from; ++it) {
    if (standing && it->broken != now.broken) return false;
    if (!within_tolerance(*it, now)) return false;
    if (standing && it->t >= half && creep(*it, now) > creep_limit_) return false;
  }
  return true;
}

StopReason StopRule::check(const Check& c) {
  window_.push_back(c);
  const double keep = std::max(settle_tff_, stand_tff_) * tau_ * (1 + 1e-9);
  while (window_.size() > 1 && c.t - window_[1].t >= keep) window_.pop_front();
  if (c.broken != last_broken_) last_break_ = c.t, last_broken_ = c.broken;
  if (c.rms >= v_rest_) last_moving_ = c.t;
  collapsed_ = c.m.displaced >= stable_fraction_;

  const bool hold = hold_tff_ > 0;
  auto fires = [&](StopReason r) {
    if (!hold) return true;
    double& first = first_fired_[static_cast<int>(r) - 1];
    if (first < 0) first = c.t / tau_;
    return false;
  };
  if (hold && c.t >= hold_tff_ * tau_ * (1 - 1e-12)) return StopReason::Hold;
  // (only a collapsed column: one that stands still may still fail after a static period, see `standing`)
  if (collapsed_ && c.t - std::max(last_moving_, last_break_) >= quiet_tff_ * tau_ && fires(StopReason::Rest))
    return StopReason::Rest;
  if (collapsed_ ? window_holds(settle_tff_ * tau_, false, c) && fires(StopReason::Settled)
                 : window_holds(stand_tff_ * tau_, true, c) && fires(StopReason::Standing))
    return collapsed_ ? StopReason::Settled : StopReason::Standing;
  if (!hold && c.t > max_tff_ * tau_) {
    // A column that stood to max_tff, unchanged with no bond broken over the settle window at least, is a
    // column that stands (a campaign whose max_tff is below the stand window), not a run that failed.
    if (!collapsed_ && window_holds(std::min(settle_tff_, stand_tff_) * tau_, true, c)) return StopReason::Standing;
    return StopReason::MaxTime;
  }
  return StopReason::None;
}

std::string StopRule::log() const {
  std::string s;
  char buf[64];
  for (int r = 0; r < 3; ++r)
    if (first_fired_[r] >= 0) {
      std::snprintf(buf, sizeof buf, "%s%s=%.3f", s.empty() ? "" : ";", stop_reason_name(StopReason(r + 1)),
                    first_fired_[r]);
      s += buf;
    }
  return s;
}

namespace {
constexpr char kTag[9] = "STOPRULE";
constexpr char kCreep[9] = "STOPCRP1";  // the creep measure's state (absent from older checkpoints: no creep read)
constexpr char kEnd[9] = "STOPEND.";
}  // namespace

void StopRule::save(std::ostream& out) const {
  using namespace bin;
  put_tag(out, kTag);
  for (double v : {tau_, L0_, H0_, v_rest_, quiet_tff_, settle_tff_, stand_tff_, max_tff_, hold_tff_, tol_.eta,
                   tol_.height, tol_.phi, tol_.fragments, stable_fraction_, last_moving_, last_break_})
    put(out, v);
  put(out, last_broken_);
  put(out, collapsed_);
  for (double v : first_fired_) put(out, v);
  put(out, static_cast<uint64_t>(window_.size()));
  for (const Check& c : window_) {
    put(out, c.t), put(out, c.rms), put(out, c.broken);
    put(out, c.m.front), put(out, c.m.height), put(out, c.m.phi), put(out, c.m.displaced), put(out, c.m.fragments);
  }
  put_tag(out, kCreep);
  put(out, creep_limit_);
  put(out, corner_);
  for (const Check& c : window_) put(out, c.cx), put(out, c.cz);
  put_tag(out, kEnd);
}

void StopRule::load(std::istream& in) {
  using namespace bin;
  expect_tag(in, kTag);
  StopRule r;
  for (double* v : {&r.tau_, &r.L0_, &r.H0_, &r.v_rest_, &r.quiet_tff_, &r.settle_tff_, &r.stand_tff_, &r.max_tff_,
                    &r.hold_tff_, &r.tol_.eta, &r.tol_.height, &r.tol_.phi, &r.tol_.fragments, &r.stable_fraction_,
                    &r.last_moving_, &r.last_break_})
    get(in, *v);
  get(in, r.last_broken_);
  get(in, r.collapsed_);
  for (double& v : r.first_fired_) get(in, v);
  uint64_t n = 0;
  get(in, n);
  if (n > (uint64_t(1) << 32)) throw std::runtime_error("checkpoint corrupt (stop rule window)");
  for (uint64_t k = 0; k < n; ++k) {
    Check c;
    get(in, c.t), get(in, c.rms), get(in, c.broken);
    get(in, c.m.front), get(in, c.m.height), get(in, c.m.phi), get(in, c.m.displaced), get(in, c.m.fragments);
    c.cx.fill(std::numeric_limits<double>::quiet_NaN()), c.cz.fill(std::numeric_limits<double>::quiet_NaN());
    r.window_.push_back(c);
  }
  if (bin::next_tag_is(in, kCreep)) {
    get(in, r.creep_limit_);
    get(in, r.corner_);
    if (r.corner_.size() > std::size_t(kCornerGrains)) throw std::runtime_error("checkpoint corrupt (stop rule corner)");
    for (Check& c : r.window_) get(in, c.cx), get(in, c.cz);
  }
  expect_tag(in, kEnd);
  *this = std::move(r);
}

}  // namespace talus
