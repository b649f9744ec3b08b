// The driver loop: the protocol of docs/physics.md ("The scene") phase by phase, the stop rule's
// checks (engine/stop_rule.hpp), the stability guard and the observer calls. The numerical work is
// the stepper's (engine/stepper.cpp: runs of steps in one parallel region), lent this state through a
// StepView, with the pair law in contact_law.hpp and the half kicks in verlet.hpp.
#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace talus {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Paused: return "paused";
    case Outcome::AtRest: return "at_rest";
    case Outcome::Stable: return "stable";
    case Outcome::MaxTime: return "max_time";
    case Outcome::Unstable: return "unstable";
    case Outcome::LostParticles: return "lost_particles";
    case Outcome::SettleFailed: return "settle_failed";
  }
  return "unknown";
}

bool outcome_is_failure(Outcome o) {
  return o == Outcome::MaxTime || o == Outcome::Unstable || o == Outcome::LostParticles ||
         o == Outcome::SettleFailed;
}

Simulation::Simulation(const Params& params, int threads) : params_(params), stepper_(threads) {
  const std::string why = params_.check();
  if (!why.empty()) throw std::invalid_argument("invalid parameter: " + why);
}

void Simulation::set_threads(int threads) { stepper_.set_threads(threads); }

void Simulation::adopt_params(const Params& p) {
  if (phase_ != Phase::Settled) throw std::logic_error("adopt_params: only a settled column can be reused");
  if (settle_signature(p) != settle_signature(params_))
    throw std::invalid_argument("adopt_params: the settled column was made with other parameters");
  const std::string why = p.check();
  if (!why.empty()) throw std::invalid_argument("invalid parameter: " + why);
  params_ = p;
}

Outcome Simulation::run(const RunControl& control) {
  if (phase_ == Phase::Empty) build_column();
  if (phase_ == Phase::Settling) {
    const Outcome o = settle(control);
    if (o != Outcome::AtRest) return o;
  }
  if (phase_ == Phase::Settled) release();
  if (phase_ == Phase::Resting || phase_ == Phase::Collapsing) return collapse(control);
  return outcome_;
}

uint64_t Simulation::check_steps(double tau) const {
  return std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(StopRule::kCheckTff * tau / params_.dt())));
}

Outcome Simulation::settle(const RunControl& control) {
  if (phase_ != Phase::Settling) throw std::logic_error("settle: the column is not settling");
  const Outcome o = until_at_rest(control, column_.tau_ff, "the column did not settle");  // from the grid's height
  if (o == Outcome::AtRest) {
    settle_steps_ = steps_;
    phase_ = Phase::Settled;
  }
  return o;
}

Outcome Simulation::until_at_rest(const RunControl& control, double tau, const char* what) {
  const uint64_t every = check_steps(tau);
  const double v_rest = params_.settle_rest_velocity * std::sqrt(params_.gravity * params_.radius);
  const uint64_t tick = control.on_tick ? control.tick_steps : 0;
  while (true) {
    advance(steps_to_next_event(every, tick, every));
    if (steps_ % every == 0) {
      if (record_blow_up(column_.H0)) return finish(Outcome::Unstable), outcome_;
      // at rest: slow, after at least one free-fall time (the grains must have fallen first)
      if (time_ >= tau && rms_speed() < v_rest) return Outcome::AtRest;
      if (time_ > params_.settle_max_tff * tau) {
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "%s within settle_max_tff = %g tau_ff (rms speed %.3g m/s, "
                      "rest below %.3g m/s); raise settle_max_tff or settle_rest_velocity",
                      what, params_.settle_max_tff, rms_speed(), v_rest);
        failure_ = buf;
        return finish(Outcome::SettleFailed), outcome_;
      }
    }
    if (control.on_tick && steps_ % control.tick_steps == 0 && !control.on_tick(*this)) return Outcome::Paused;
  }
}

// release: after_rest. The bonded column comes to rest inside its walls by the settling criterion, in the
// time of the settled column; then the wall goes, t = 0.
Outcome Simulation::rest_in_walls(const RunControl& control) {
  const Outcome o = until_at_rest(control, column_.tau_ff, "the bonded column did not come to rest in its walls");
  if (o != Outcome::AtRest) return o;
  remove_right_wall();
  rebuild_pairs();
  start_collapse();
  return o;
}

Outcome Simulation::collapse(const RunControl& control) {
  if (phase_ == Phase::Resting) {
    const Outcome o = rest_in_walls(control);
    if (o != Outcome::AtRest) return o;
  }
  if (phase_ != Phase::Collapsing) throw std::logic_error("collapse: the column is not released");
  const uint64_t every = check_steps(column_.tau_ff);
  if (next_obs_.size() != observers_.size()) notify_observers();  // samples step 0, or re-arms after a restore
  const uint64_t tick = control.on_tick ? control.tick_steps : 0;
  const double overlap_limit = params_.max_overlap_ratio * params_.radius;
  while (true) {
    // the steps up to the next check, sample or tick at once; a step past the overlap limit ends them
    advance(steps_to_next_event(every, tick, every), overlap_limit);
    if (!observers_.empty()) notify_observers();
    if (max_overlap_step_ > overlap_limit && record_blow_up(column_.H0)) return finish(Outcome::Unstable), outcome_;
    if (steps_ % every == 0) {
      if (record_blow_up(column_.H0)) return finish(Outcome::Unstable), outcome_;
      if (freeze_lost_grains()) return finish(Outcome::LostParticles), outcome_;
      const OutcomeMeasures m = probe_ ? probe_->measure(*this) : engine_measures();
      StopRule::Check c = stop_check();
      c.m = m;
      const StopReason why = stop_.check(c);
      if (why == StopReason::MaxTime) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "still changing at max_tff = %g tau_ff (t = %.4g s, rms speed %.3g m/s); raise max_tff, or "
                      "the stop rule's tolerances (docs/stop_rule.md)",
                      params_.max_tff, time_, rms_speed());
        failure_ = buf;
        return finish(Outcome::MaxTime), outcome_;
      }
      if (why != StopReason::None) {
        ended_by_ = why;
        finish(stop_.collapsed() ? Outcome::AtRest : Outcome::Stable);
        return outcome_;
      }
    }
    if (control.on_tick && steps_ % control.tick_steps == 0 && !control.on_tick(*this)) return Outcome::Paused;
  }
}

StopRule::Check Simulation::stop_check() const {
  StopRule::Check c;
  c.t = time_, c.rms = rms_speed(), c.broken = bonds_broken_;
  const std::vector<int32_t>& ids = stop_.corner_ids();
  c.cx.fill(std::numeric_limits<double>::quiet_NaN()), c.cz.fill(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < p_.size(); ++k)
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (p_.id[k] == ids[i]) c.cx[i] = p_.x[k], c.cz[i] = p_.z[k];
  return c;
}

// The stop rule's corner: the mobile grains farthest towards the column's top-right corner at release, by
// x/L0 + z/H0 (x + z in a hand-made scene without a column), ties by id.
std::vector<int32_t> Simulation::corner_grains() const {
  const bool scaled = column_.L0 > 0 && column_.H0 > 0;
  std::vector<std::pair<double, int32_t>> score;
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.mobile(k))
      score.push_back({-(scaled ? p_.x[k] / column_.L0 + p_.z[k] / column_.H0 : p_.x[k] + p_.z[k]), p_.id[k]});
  const std::size_t n = std::min<std::size_t>(score.size(), StopRule::kCornerGrains);
  std::partial_sort(score.begin(), score.begin() + static_cast<std::ptrdiff_t>(n), score.end());
  std::vector<int32_t> ids;
  for (std::size_t k = 0; k < n; ++k) ids.push_back(score[k].second);
  return ids;
}

// The stop rule's measures for a scene without a probe: the front and height of all mobile grains
// (not of the main mass), no Phi, the intact bonds standing in for the fragments.
OutcomeMeasures Simulation::engine_measures() const {
  OutcomeMeasures m;
  m.front = m.height = -std::numeric_limits<double>::infinity();
  const double lim2 = std::pow(StopRule::kDisplacedRadii * params_.radius, 2);
  double v_all = 0, v_moved = 0;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if (!p_.mobile(k)) continue;
    m.front = std::max(m.front, p_.x[k] + p_.radius[k]);
    m.height = std::max(m.height, p_.z[k] + p_.radius[k]);
    const double v = p_.radius[k] * p_.radius[k] * p_.radius[k];
    const double dx = p_.x[k] - p_.x0[k], dz = p_.z[k] - p_.z0[k];
    v_all += v;
    if (dx * dx + dz * dz > lim2) v_moved += v;
  }
  m.displaced = v_all > 0 ? v_moved / v_all : 0.0;
  m.fragments = bonds_intact();
  return m;
}

void Simulation::step(uint64_t n) {
  if (phase_ == Phase::Empty || phase_ == Phase::Finished) throw std::logic_error("step: nothing to step");
  const bool sampled = phase_ == Phase::Collapsing && !observers_.empty();
  if (sampled && next_obs_.size() != observers_.size()) notify_observers();
  for (uint64_t left = n; left > 0;) {
    const uint64_t k = sampled ? steps_to_next_event(0, 0, left) : left;
    advance(k);
    left -= k;
    if (sampled) notify_observers();
  }
}

// The steps until the next multiple of check_every or tick_every (0: none), the next observer sample
// in a collapse, or `most`, whichever comes first; at least one.
uint64_t Simulation::steps_to_next_event(uint64_t check_every, uint64_t tick_every, uint64_t most) const {
  uint64_t k = most;
  if (check_every) k = std::min(k, check_every - steps_ % check_every);
  if (tick_every) k = std::min(k, tick_every - steps_ % tick_every);
  if (phase_ == Phase::Collapsing)
    for (uint64_t next : next_obs_)
      if (next > steps_) k = std::min(k, next - steps_);
  return std::max<uint64_t>(k, 1);
}

uint64_t Simulation::advance(uint64_t n, double overlap_limit) {
  // (a list whose reference positions are not the particles' would make the kick read past them)
  if (!forces_valid_ || pairs_.x_ref().size() != p_.size()) {
    rebuild_pairs();
    p_.reset_prediction();
    compute_forces();
  }
  return stepper_.advance(view(), n, overlap_limit);
}

StepView Simulation::view() {
  StepView v;
  v.params = &params_;
  if (model_on_) {  // the model choices act from bonding on
    v.law = params_.tangential_law == kPaperLaw ? TangentialLaw::Paper : TangentialLaw::Spring;
    v.cap = params_.friction_cap == kCapNet ? FrictionCap::Net : FrictionCap::Contact;
  }
  v.particles = &p_;
  v.pairs = &pairs_;
  v.range = range_;
  v.keep_bonds = phase_ == Phase::Collapsing || phase_ == Phase::Resting;
  v.bonds_made = bonds_made_;
  v.steps = &steps_, v.time = &time_;
  v.dissipated = &e_dissipated_, v.broken = &e_broken_, v.bonds_broken = &bonds_broken_;
  v.max_overlap = &max_overlap_step_;
  return v;
}

void Simulation::compute_forces() {
  stepper_.evaluate(view());
  forces_valid_ = true;
}

void Simulation::rebuild_pairs() { stepper_.rebuild_pairs(view()); }

double Simulation::rms_speed() const {
  double s = 0;
  int64_t n = 0;
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.mobile(k)) s += p_.vx[k] * p_.vx[k] + p_.vz[k] * p_.vz[k], ++n;
  return n ? std::sqrt(s / double(n)) : 0.0;
}

Energy Simulation::energy() const {
  Energy e;
  const double g = params_.gravity, kn = params_.kn, kt = params_.kt(), C = params_.bond_force();
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if (!p_.mobile(k)) continue;
    const double m = p_.mass[k], I = 0.4 * m * p_.radius[k] * p_.radius[k];
    e.kinetic += 0.5 * m * (p_.vx[k] * p_.vx[k] + p_.vz[k] * p_.vz[k]) + 0.5 * I * p_.omega[k] * p_.omega[k];
    e.potential += m * g * p_.z[k];
  }
  const auto& f = pairs_.first();
  const auto& s = pairs_.second();
  // the paper's law stores nothing tangentially (its spring array holds the slip length u_t)
  const bool springs = !(model_on_ && params_.tangential_law == kPaperLaw);
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    const int32_t i = f[q], j = s[q];
    const double dx = p_.x[j] - p_.x[i], dz = p_.z[j] - p_.z[i];
    const double gap = std::sqrt(dx * dx + dz * dz) - p_.radius[i] - p_.radius[j];
    if (gap < 0) e.elastic += 0.5 * kn * gap * gap;
    if (springs) e.elastic += 0.5 * kt * pairs_.spring()[q] * pairs_.spring()[q];
    if (pairs_.bonded()[q]) e.bond += C * gap;
  }
  e.dissipated = e_dissipated_;
  e.broken = e_broken_;
  return e;
}

void Simulation::notify_observers() {
  if (next_obs_.size() != observers_.size()) {  // first call of the collapse, or after a restore
    next_obs_.resize(observers_.size());
    for (std::size_t o = 0; o < observers_.size(); ++o) {
      if (steps_ == 0) observers_[o]->sample(*this);
      next_obs_[o] = observers_[o]->next_sample(steps_);
    }
    return;
  }
  for (std::size_t o = 0; o < observers_.size(); ++o)
    if (steps_ >= next_obs_[o]) {
      observers_[o]->sample(*this);
      next_obs_[o] = observers_[o]->next_sample(steps_);
    }
}

void Simulation::finish(Outcome o) {
  outcome_ = o;
  phase_ = Phase::Finished;
  for (auto* obs : observers_) obs->finish(*this, o);
}

}  // namespace talus
