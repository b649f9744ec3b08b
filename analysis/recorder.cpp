#include "analysis/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <numeric>
#include <ostream>
#include <stdexcept>
#include <string>

#include "analysis/by_id.hpp"
#include "analysis/clusters.hpp"
#include "analysis/energy_budget.hpp"
#include "analysis/fragments.hpp"
#include "analysis/front_runout.hpp"
#include "analysis/grain_size_phi.hpp"
#include "analysis/near_pairs.hpp"
#include "engine/binary_io.hpp"
#include "engine/simulation.hpp"

namespace talus {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<uint8_t> mobile_mask(const Particles& p) {
  std::vector<uint8_t> m(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) m[k] = p.kind[k] == Kind::Mobile;
  return m;
}

// Contact clusters for the main mass. With max_gap = 0 (docs/measurements.md) the engine's pair list holds
// every contact; for the near-contact variant it does not hold every pair within max_gap (its
// guarantee stops at the bond range), so those pairs are found afresh.
Clusters main_mass_clusters(std::span<const double> x, std::span<const double> z, std::span<const double> radius,
                            std::span<const uint8_t> member, std::span<const int32_t> first,
                            std::span<const int32_t> second, double max_gap) {
  if (max_gap == 0) return contact_clusters(x, z, radius, member, first, second);
  const PairIndices near = pairs_within_gap(x, z, radius, member, max_gap);
  return contact_clusters(x, z, radius, member, near.first, near.second, max_gap);
}

// --- serialization of the plain result structs -------------------------------------------------
using bin::get;
using bin::put;

template <class S, class F>  // S: TimeSeries or const TimeSeries
void for_each_series(S& s, F&& f) {  // one list of the fields, for save and load alike
  f(s.t), f(s.front), f(s.eps), f(s.kinetic), f(s.potential), f(s.elastic), f(s.bond), f(s.dissipated),
      f(s.broken), f(s.bonds_intact), f(s.fragments), f(s.largest_fragment), f(s.height), f(s.phi), f(s.displaced);
}
template <class S, class F>  // S: Deposit or const Deposit
void for_each_deposit(S& d, F&& f) {
  f(d.id), f(d.x), f(d.z), f(d.radius), f(d.z0), f(d.fragment), f(d.fragment_size), f(d.displaced), f(d.main_mass);
}
template <class S, class F>  // S: RunResult or const RunResult
void for_each_scalar(S& r, F&& f) {
  f(r.L0), f(r.H0), f(r.a), f(r.tau_ff), f(r.L_inf), f(r.H_inf), f(r.eta), f(r.phi), f(r.eps_inf), f(r.fragments),
      f(r.largest_fragment), f(r.bonds_made), f(r.bonds_broken), f(r.lost), f(r.t_end), f(r.steps), f(r.settle_steps),
      f(r.energy_initial), f(r.energy_closure);
}

void put_series(std::ostream& o, const TimeSeries& s) {
  for_each_series(s, [&](const auto& v) { put(o, v); });
}
void get_series(std::istream& i, TimeSeries& s) {
  for_each_series(s, [&](auto& v) { get(i, v); });
}
void put_result(std::ostream& o, const RunResult& r) {
  put(o, r.outcome);
  put(o, r.failure);
  for_each_scalar(r, [&](const auto& v) { put(o, v); });
  put_series(o, r.series);
  for_each_deposit(r.deposit, [&](const auto& v) { put(o, v); });
  put(o, r.grain.s);
  put(o, r.grain.F);
}
void get_result(std::istream& i, RunResult& r) {
  get(i, r.outcome);
  get(i, r.failure);
  for_each_scalar(r, [&](auto& v) { get(i, v); });
  get_series(i, r.series);
  for_each_deposit(r.deposit, [&](auto& v) { get(i, v); });
  get(i, r.grain.s);
  get(i, r.grain.F);
}

constexpr uint32_t kFormatVersion = 2;  // 2: the series hold height, phi and displaced

}  // namespace

CollapseRecorder::CollapseRecorder(const AnalysisParams& params) : params_(params) {
  const std::string why = params_.check();
  if (!why.empty()) throw std::invalid_argument("CollapseRecorder: " + why);
}

uint64_t CollapseRecorder::next_sample(uint64_t step) const {
  if (!scheduled_) return step + 1;  // 1 at release; the first sample() then learns dt and tau_ff
  return schedule_.next_after(step);
}

void CollapseRecorder::sample(const Simulation& sim) {
  if (finished_) return;
  if (!scheduled_) {
    dt_ = sim.params().dt();
    tau_ff_ = sim.column().tau_ff;
    if (!(tau_ff_ > 0)) {
      // A hand-made scene (begin_free_run) has no column: use the engine's own definition,
      // tau_ff = sqrt(H0 / 2g) with H0 = max(z + R) over the mobile particles, on this state.
      const Particles& p = sim.particles();
      double h0 = 0;
      for (std::size_t k = 0; k < p.size(); ++k)
        if (p.kind[k] == Kind::Mobile) h0 = std::max(h0, p.z[k] + p.radius[k]);
      tau_ff_ = std::sqrt(h0 / (2.0 * sim.params().gravity));
    }
    if (!(tau_ff_ > 0) || !std::isfinite(tau_ff_))
      throw std::logic_error("CollapseRecorder: tau_ff is not positive (no column and no height above z = 0)");
    schedule_ = SampleSchedule(params_, dt_, tau_ff_);
    scheduled_ = true;
  }
  if (!released_) {
    if (sim.steps() != 0)
      throw std::logic_error("CollapseRecorder: first sample at collapse step " + std::to_string(sim.steps()) +
                             ", not at release (step 0): attach the recorder before release, or load() its state "
                             "from the checkpoint the run resumed from");
    const Particles& p = sim.particles();
    int32_t max_id = -1;
    for (std::size_t k = 0; k < p.size(); ++k) max_id = std::max(max_id, p.id[k]);
    release_x_.assign(static_cast<std::size_t>(max_id + 1), kNaN);
    release_z_.assign(static_cast<std::size_t>(max_id + 1), kNaN);
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p.kind[k] == Kind::Mobile) release_x_[p.id[k]] = p.x[k], release_z_[p.id[k]] = p.z[k];
    released_ = true;
  } else if (!series_.t.empty() && sim.steps() == last_step_) {
    return;  // this state is sampled already
  }
  append_sample(sim);
}

// The outcome as the state stands (slot order is fine: counts, sizes and maxima do not depend on the
// labelling, and a tie for the main mass is broken by permanent id, as in the deposit).
CollapseRecorder::StateMeasures CollapseRecorder::measure_state(const Simulation& sim) const {
  const Particles& p = sim.particles();
  const PairList& pairs = sim.pairs();
  const std::vector<uint8_t> mobile = mobile_mask(p);
  const Clusters contacts = main_mass_clusters(p.x, p.z, p.radius, mobile, pairs.first(), pairs.second(),
                                              params_.contact_gap_ratio * sim.params().radius);
  const Clusters fragments = bond_clusters(mobile, pairs.first(), pairs.second(), pairs.bonded());
  const MainMass main = main_mass(p.x, p.radius, contacts, p.id);
  StateMeasures out;
  out.stats = fragment_stats(p.radius, fragments);
  // Phi and the displaced volume of the state: the deposit's definitions, on the grains displaced so far
  const std::vector<int32_t> size_of = fragment_size_of(fragments);
  const double limit2 = std::pow(params_.displaced_ratio * sim.params().radius, 2);
  std::vector<uint8_t> moved(p.size(), 0);
  double v_all = 0, v_moved = 0;
  int64_t n_mobile = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!mobile[k]) continue;
    ++n_mobile;
    const auto id = static_cast<std::size_t>(p.id[k]);
    const double v = p.radius[k] * p.radius[k] * p.radius[k];
    v_all += v;
    if (id < release_x_.size() && !std::isnan(release_x_[id])) {
      const double dx = p.x[k] - release_x_[id], dz = p.z[k] - release_z_[id];
      moved[k] = dx * dx + dz * dz > limit2;
    }
    if (moved[k]) v_moved += v;
  }
  out.m.front = main.front;
  out.m.height = deposit_height(p.z, p.radius, mobile);
  out.m.phi = fragmentation_degree(grain_size_curve(p.radius, size_of, moved), n_mobile);
  out.m.displaced = v_all > 0 ? v_moved / v_all : 0.0;
  out.m.fragments = out.stats.count;
  return out;
}

// The stop rule checks every 0.05 tau_ff, on the steps where the linear samples fall: the sample just
// taken of this state serves, instead of measuring it twice.
OutcomeMeasures CollapseRecorder::measure(const Simulation& sim) const {
  if (last_measured_.sim == &sim && last_measured_.step == sim.steps() && !series_.t.empty() &&
      series_.t.back() == sim.time())
    return last_measured_.m;
  return measure_state(sim).m;
}

void CollapseRecorder::append_sample(const Simulation& sim) {
  const StateMeasures sm = measure_state(sim);
  last_measured_ = {&sim, sim.steps(), sm.m};
  const Energy e = sim.energy();
  series_.t.push_back(sim.time());
  series_.front.push_back(sm.m.front);
  series_.eps.push_back(sm.stats.fine_fraction);
  series_.kinetic.push_back(e.kinetic);
  series_.potential.push_back(e.potential);
  series_.elastic.push_back(e.elastic);
  series_.bond.push_back(e.bond);
  series_.dissipated.push_back(e.dissipated);
  series_.broken.push_back(e.broken);
  series_.bonds_intact.push_back(sim.bonds_intact());
  series_.fragments.push_back(sm.stats.count);
  series_.largest_fragment.push_back(sm.stats.largest);
  series_.height.push_back(sm.m.height);
  series_.phi.push_back(sm.m.phi);
  series_.displaced.push_back(sm.m.displaced);
  last_step_ = sim.steps();
}

void CollapseRecorder::finish(const Simulation& sim, Outcome outcome) {
  RunResult& r = result_;
  r = RunResult{};
  r.outcome = outcome_name(outcome);
  r.failure = sim.failure();
  const Column& col = sim.column();
  r.L0 = col.L0, r.H0 = col.H0, r.a = col.a, r.tau_ff = col.tau_ff;
  r.bonds_made = sim.bonds_made();
  r.bonds_broken = sim.bonds_made() - sim.bonds_intact();
  r.lost = sim.lost();
  r.settle_steps = sim.settle_steps();
  if (released_) {
    if (series_.t.empty() || sim.steps() != last_step_) append_sample(sim);  // the final state
    r.t_end = sim.time();
    r.steps = sim.steps();
    measure_deposit(sim);
    const EnergyBudget b = energy_budget(series_);
    r.energy_initial = b.initial_total;
    r.energy_closure = b.closure;
  } else {
    // Finished before release (settling failed or blew up): nothing was measured.
    r.steps = 0;
    r.t_end = 0;
    r.L_inf = r.H_inf = r.eta = r.phi = r.eps_inf = r.energy_initial = r.energy_closure = kNaN;
  }
  r.series = series_;
  finished_ = true;
}

void CollapseRecorder::measure_deposit(const Simulation& sim) {
  RunResult& r = result_;
  const Particles& p = sim.particles();
  const ByIdView v = mobile_by_id(p, sim.pairs());
  const std::size_t n = v.slot.size();
  const std::vector<uint8_t> all(n, 1);
  const Clusters contacts = main_mass_clusters(v.x, v.z, v.radius, all, v.first, v.second,
                                              params_.contact_gap_ratio * sim.params().radius);
  const Clusters fragments = bond_clusters(all, v.first, v.second, v.bonded);
  const MainMass main = main_mass(v.x, v.radius, contacts);
  const FragmentStats fs = fragment_stats(v.radius, fragments);
  const std::vector<int32_t> size_of = fragment_size_of(fragments);

  Deposit& d = r.deposit;
  const double limit = params_.displaced_ratio * sim.params().radius;
  for (std::size_t i = 0; i < n; ++i) {
    const int32_t id = p.id[v.slot[i]];
    const bool known = static_cast<std::size_t>(id) < release_x_.size() && !std::isnan(release_x_[id]);
    const double x_rel = known ? release_x_[id] : kNaN, z_rel = known ? release_z_[id] : kNaN;
    const double dx = v.x[i] - x_rel, dz = v.z[i] - z_rel;
    d.id.push_back(id);
    d.x.push_back(v.x[i]);
    d.z.push_back(v.z[i]);
    d.radius.push_back(v.radius[i]);
    d.z0.push_back(z_rel);
    d.fragment.push_back(fragments.label[i]);
    d.fragment_size.push_back(size_of[i]);
    d.displaced.push_back(known && std::sqrt(dx * dx + dz * dz) > limit);
    d.main_mass.push_back(contacts.label[i] == main.label && main.label != Clusters::kNone);
  }
  r.L_inf = main.front;
  r.eta = r.L0 > 0 ? normalised_runout(r.L_inf, r.L0) : kNaN;
  r.H_inf = deposit_height(v.z, v.radius, all);
  r.eps_inf = fs.fine_fraction;
  r.fragments = fs.count;
  r.largest_fragment = fs.largest;
  r.grain = grain_size_curve(d.radius, d.fragment_size, d.displaced);
  r.phi = fragmentation_degree(r.grain, static_cast<int64_t>(n));
}

RunResult CollapseRecorder::result() const {
  if (!finished_) throw std::logic_error("CollapseRecorder::result: the collapse has not finished");
  return result_;
}

void CollapseRecorder::save(std::ostream& out) const {
  bin::put_tag(out, "TALUSREC");
  put(out, kFormatVersion);
  put(out, params_.displaced_ratio);
  put(out, params_.sample_dt_tff);
  put(out, params_.log_start_tff);
  put(out, params_.samples_per_decade);
  put(out, params_.contact_gap_ratio);
  put(out, static_cast<uint8_t>(scheduled_));
  put(out, dt_);
  put(out, tau_ff_);
  put(out, static_cast<uint8_t>(released_));
  put(out, release_x_);
  put(out, release_z_);
  put(out, last_step_);
  put_series(out, series_);
  put(out, static_cast<uint8_t>(finished_));
  put_result(out, result_);
  bin::put_tag(out, "RECORDED");
  if (!out) throw std::runtime_error("CollapseRecorder::save: write failed");
}

void CollapseRecorder::load(std::istream& in) {
  bin::expect_tag(in, "TALUSREC");
  uint32_t version = 0;
  get(in, version);
  if (version != kFormatVersion)
    throw std::runtime_error("CollapseRecorder::load: state of format version " + std::to_string(version) +
                             ", this build reads version " + std::to_string(kFormatVersion));
  AnalysisParams saved;
  get(in, saved.displaced_ratio);
  get(in, saved.sample_dt_tff);
  get(in, saved.log_start_tff);
  get(in, saved.samples_per_decade);
  get(in, saved.contact_gap_ratio);
  if (saved.displaced_ratio != params_.displaced_ratio || saved.sample_dt_tff != params_.sample_dt_tff ||
      saved.log_start_tff != params_.log_start_tff || saved.samples_per_decade != params_.samples_per_decade ||
      saved.contact_gap_ratio != params_.contact_gap_ratio)
    throw std::runtime_error("CollapseRecorder::load: the saved state was recorded with other analysis parameters");
  CollapseRecorder r(params_);  // read into a fresh recorder: a failed load leaves *this untouched
  uint8_t flag = 0;
  get(in, flag), r.scheduled_ = flag != 0;
  get(in, r.dt_);
  get(in, r.tau_ff_);
  get(in, flag), r.released_ = flag != 0;
  get(in, r.release_x_);
  get(in, r.release_z_);
  get(in, r.last_step_);
  get_series(in, r.series_);
  get(in, flag), r.finished_ = flag != 0;
  get_result(in, r.result_);
  bin::expect_tag(in, "RECORDED");
  if (r.scheduled_) r.schedule_ = SampleSchedule(params_, r.dt_, r.tau_ff_);
  *this = std::move(r);
}

}  // namespace talus
