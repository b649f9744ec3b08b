#include "analysis/capture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string>

#include "analysis/by_id.hpp"
#include "analysis/clusters.hpp"
#include "analysis/fragments.hpp"
#include "engine/binary_io.hpp"
#include "engine/grain_stress.hpp"
#include "engine/particles.hpp"
#include "engine/simulation.hpp"

namespace talus {

namespace {

using bin::get;
using bin::put;

// 2: snapshots carry their bond list and the walls; 3: and the fields of snapshot_fields
constexpr uint32_t kFormatVersion = 3;
constexpr double kCountStartTff = 0.01;  // the first interval of a count of snapshots, in tau_ff

// Steps in `tff` free-fall times, at least one.
uint64_t steps_of(double tff, double tau_ff, double dt) {
  return std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(tff * tau_ff / dt)));
}

uint64_t next_multiple(uint64_t every, uint64_t step) { return (step / every + 1) * every; }

template <class S, class F>  // S: Snapshot or const Snapshot; one list of the fields for save and load
void for_each_field(S& s, uint32_t version, F&& f) {
  f(s.step), f(s.t), f(s.id), f(s.x), f(s.z), f(s.vx), f(s.vz), f(s.omega), f(s.radius), f(s.z0), f(s.fragment),
      f(s.fragment_size), f(s.bonds);
  if (version >= 2) f(s.bond_a), f(s.bond_b), f(s.wall_x), f(s.wall_z), f(s.wall_radius);
  if (version >= 3) f(s.contact_fx), f(s.contact_fz), f(s.contacts), f(s.stress_xx), f(s.stress_xz), f(s.stress_zz);
}
template <class C, class F>  // C: CrackRecord or const CrackRecord
void for_each_crack_field(C& c, F&& f) {
  f(c.recorded), f(c.dt_check), f(c.bonds_at_release), f(c.t), f(c.t_intact), f(c.a), f(c.b);
}

}  // namespace

CaptureRecorder::CaptureRecorder(const AnalysisParams& params) : params_(params) {
  const std::string why = params_.check();
  if (!why.empty()) throw std::invalid_argument("CaptureRecorder: " + why);
}

uint64_t CaptureRecorder::next_sample(uint64_t step) const {
  if (!scheduled_) return step + 1;
  uint64_t next = UINT64_MAX;
  if (every_) next = std::min(next, next_multiple(every_, step));
  if (crack_every_) next = std::min(next, next_multiple(crack_every_, step));
  return next;
}

void CaptureRecorder::learn_schedule(const Simulation& sim) {
  dt_ = sim.params().dt();
  tau_ff_ = sim.column().tau_ff;
  if (!(tau_ff_ > 0)) {  // a hand-made scene: tau_ff from its height, as CollapseRecorder does
    const Particles& p = sim.particles();
    double h0 = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.mobile(k)) h0 = std::max(h0, p.z[k] + p.radius[k]);
    tau_ff_ = std::sqrt(h0 / (2.0 * sim.params().gravity));
  }
  if (!(tau_ff_ > 0) || !std::isfinite(tau_ff_))
    throw std::logic_error("CaptureRecorder: tau_ff is not positive (no column and no height above z = 0)");
  if (params_.snapshot_every_tff > 0) every_ = steps_of(params_.snapshot_every_tff, tau_ff_, dt_);
  if (params_.snapshots > 0) every_ = steps_of(kCountStartTff, tau_ff_, dt_);
  if (params_.crack_dt_tff > 0) {
    crack_every_ = steps_of(params_.crack_dt_tff, tau_ff_, dt_);
    cracks_.recorded = true;
    cracks_.dt_check = double(crack_every_) * dt_;
  }
  scheduled_ = true;
}

void CaptureRecorder::sample(const Simulation& sim) {
  if (finished_) return;
  const uint64_t s = sim.steps();
  if (!scheduled_) {
    if (s != 0)
      throw std::logic_error("CaptureRecorder: first sample at collapse step " + std::to_string(s) +
                             ", not at release (step 0): attach it before release, or load() its saved state");
    learn_schedule(sim);
  }
  if (sampled_ && s == last_step_) return;
  if (crack_every_ && s % crack_every_ == 0) check_cracks(sim);
  if (every_ && s % every_ == 0) {
    take_snapshot(sim);
    if (params_.snapshots > 0 && snaps_.size() > 2 * static_cast<std::size_t>(params_.snapshots)) {
      thin();
      every_ *= 2;
    }
  }
  last_step_ = s;
  sampled_ = true;
}

void CaptureRecorder::finish(const Simulation& sim, Outcome) {
  if (finished_) return;
  finished_ = true;
  if (!scheduled_) return;  // ended before release: nothing to keep
  if (crack_every_) check_cracks(sim);
  if (!snapshots_on()) return;
  if (params_.snapshots > 0) {
    const auto k = static_cast<std::size_t>(params_.snapshots), n = snaps_.size(), half = (n + 1) / 2;
    if (n > k && (half > k ? half - k : k - half) < n - k) thin(), every_ *= 2;
  }
  if (snaps_.empty() || snaps_.back().step != sim.steps()) take_snapshot(sim);  // the final state
}

void CaptureRecorder::thin() {
  std::size_t w = 0;
  for (std::size_t r = 0; r < snaps_.size(); r += 2, ++w)
    if (w != r) snaps_[w] = std::move(snaps_[r]);  // (a self-move would empty the first)
  snaps_.resize(w);
}

void CaptureRecorder::take_snapshot(const Simulation& sim) {
  const Particles& p = sim.particles();
  const ByIdView v = mobile_by_id(p, sim.pairs());
  const std::size_t n = v.slot.size();
  const std::vector<uint8_t> all(n, 1);
  const Clusters fragments = bond_clusters(all, v.first, v.second, v.bonded);
  Snapshot s;
  s.step = sim.steps();
  s.t = sim.time();
  s.x = v.x, s.z = v.z, s.radius = v.radius;
  s.fragment = fragments.label;
  s.fragment_size = fragment_size_of(fragments);
  s.id.resize(n), s.vx.resize(n), s.vz.resize(n), s.omega.resize(n), s.z0.resize(n);
  for (std::size_t r = 0; r < n; ++r) {
    const int32_t k = v.slot[r];
    s.id[r] = p.id[k], s.vx[r] = p.vx[k], s.vz[r] = p.vz[k], s.omega[r] = p.omega[k], s.z0[r] = p.z0[k];
  }
  s.bonds.assign(n, 0);
  for (std::size_t q = 0; q < v.first.size(); ++q)
    if (v.bonded[q]) {
      ++s.bonds[v.first[q]], ++s.bonds[v.second[q]];
      s.bond_a.push_back(std::min(v.first[q], v.second[q])), s.bond_b.push_back(std::max(v.first[q], v.second[q]));
    }
  if (params_.snapshot_fields != kSnapshotState) add_loads(sim, v.slot, s);
  if (snaps_.empty()) {  // the immobile spheres, once: by id, as the grains
    std::vector<std::pair<int32_t, std::size_t>> walls;
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.kind[k] == Kind::Floor || p.kind[k] == Kind::LeftWall || p.kind[k] == Kind::RightWall)
        walls.emplace_back(p.id[k], k);
    std::sort(walls.begin(), walls.end());
    for (const auto& [id, k] : walls)
      s.wall_x.push_back(p.x[k]), s.wall_z.push_back(p.z[k]), s.wall_radius.push_back(p.radius[k]);
  }
  snaps_.push_back(std::move(s));
}

void CaptureRecorder::add_loads(const Simulation& sim, const std::vector<int32_t>& slot, Snapshot& s) const {
  const GrainLoads g = grain_loads(sim);  // evaluated again from the state: nothing of the run changes
  const std::size_t n = slot.size();
  if (params_.snapshot_contacts()) {
    s.contact_fx.resize(n), s.contact_fz.resize(n), s.contacts.resize(n);
    for (std::size_t r = 0; r < n; ++r)
      s.contact_fx[r] = g.fx[slot[r]], s.contact_fz[r] = g.fz[slot[r]], s.contacts[r] = g.contacts[slot[r]];
  }
  if (params_.snapshot_stress()) {
    s.stress_xx.resize(n), s.stress_xz.resize(n), s.stress_zz.resize(n);
    for (std::size_t r = 0; r < n; ++r)
      s.stress_xx[r] = g.sxx[slot[r]], s.stress_xz[r] = g.sxz[slot[r]], s.stress_zz[r] = g.szz[slot[r]];
  }
}

void CaptureRecorder::check_cracks(const Simulation& sim) {
  const int64_t count = sim.bonds_intact();
  if (count == intact_count_) {  // bonds are never made again: the same count is the same bonds
    intact_t_ = sim.time();
    return;
  }
  const Particles& p = sim.particles();
  const PairList& pairs = sim.pairs();
  std::vector<uint64_t> now;
  now.reserve(static_cast<std::size_t>(std::max<int64_t>(count, 0)));
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    if (!pairs.bonded()[q]) continue;
    const auto i = static_cast<uint32_t>(p.id[pairs.first()[q]]), j = static_cast<uint32_t>(p.id[pairs.second()[q]]);
    now.push_back(uint64_t(std::min(i, j)) << 32 | std::max(i, j));
  }
  std::sort(now.begin(), now.end());
  if (intact_count_ < 0) {
    cracks_.bonds_at_release = static_cast<int64_t>(now.size());
  } else {
    std::vector<uint64_t> gone;
    std::set_difference(intact_.begin(), intact_.end(), now.begin(), now.end(), std::back_inserter(gone));
    for (uint64_t key : gone) {
      cracks_.t.push_back(sim.time());
      cracks_.t_intact.push_back(intact_t_);
      cracks_.a.push_back(static_cast<int32_t>(key >> 32));
      cracks_.b.push_back(static_cast<int32_t>(key & 0xffffffffu));
    }
  }
  intact_ = std::move(now);
  intact_count_ = count;
  intact_t_ = sim.time();
}

void CaptureRecorder::save(std::ostream& out) const {
  bin::put_tag(out, "TALUSCAP");
  put(out, kFormatVersion);
  put(out, params_.snapshot_every_tff);
  put(out, params_.snapshots);
  put(out, params_.crack_dt_tff);
  put(out, params_.snapshot_fields);
  put(out, static_cast<uint8_t>(scheduled_));
  put(out, dt_), put(out, tau_ff_), put(out, every_), put(out, crack_every_), put(out, last_step_);
  put(out, static_cast<uint8_t>(sampled_));
  put(out, static_cast<uint64_t>(snaps_.size()));
  for (const Snapshot& s : snaps_) for_each_field(s, kFormatVersion, [&](const auto& v) { put(out, v); });
  for_each_crack_field(cracks_, [&](const auto& v) { put(out, v); });
  put(out, intact_), put(out, intact_t_), put(out, intact_count_);
  put(out, static_cast<uint8_t>(finished_));
  bin::put_tag(out, "CAPTURED");
  if (!out) throw std::runtime_error("CaptureRecorder::save: write failed");
}

void CaptureRecorder::load(std::istream& in) {
  bin::expect_tag(in, "TALUSCAP");
  uint32_t version = 0;
  get(in, version);
  if (version < 1 || version > kFormatVersion)  // 1: without the bond lists and walls; 2: without the fields
    throw std::runtime_error("CaptureRecorder::load: state of format version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(kFormatVersion));
  AnalysisParams saved;
  get(in, saved.snapshot_every_tff), get(in, saved.snapshots), get(in, saved.crack_dt_tff);
  if (version >= 3) get(in, saved.snapshot_fields);
  if (saved.snapshot_every_tff != params_.snapshot_every_tff || saved.snapshots != params_.snapshots ||
      saved.crack_dt_tff != params_.crack_dt_tff || saved.snapshot_fields != params_.snapshot_fields)
    throw std::runtime_error("CaptureRecorder::load: the saved state was recorded with other output parameters");
  CaptureRecorder r(params_);  // a failed load leaves *this untouched
  uint8_t flag = 0;
  get(in, flag), r.scheduled_ = flag != 0;
  get(in, r.dt_), get(in, r.tau_ff_), get(in, r.every_), get(in, r.crack_every_), get(in, r.last_step_);
  get(in, flag), r.sampled_ = flag != 0;
  uint64_t n = 0;
  get(in, n);
  if (n > (uint64_t(1) << 24)) throw std::runtime_error("CaptureRecorder::load: corrupt snapshot count");
  r.snaps_.resize(n);
  for (Snapshot& s : r.snaps_) for_each_field(s, version, [&](auto& v) { get(in, v); });
  for_each_crack_field(r.cracks_, [&](auto& v) { get(in, v); });
  get(in, r.intact_), get(in, r.intact_t_), get(in, r.intact_count_);
  get(in, flag), r.finished_ = flag != 0;
  bin::expect_tag(in, "CAPTURED");
  *this = std::move(r);
}

}  // namespace talus
