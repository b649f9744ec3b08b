// Checkpoint and restore of the complete state: a restored run continues bitwise as if it had
// never stopped (particles in their current slots, the pair list verbatim with springs and
// bonds, forces of the current step, counters and stop-rule state). Observers save themselves.
#include <istream>
#include <ostream>
#include <stdexcept>

#include "binary_io.hpp"
#include "simulation.hpp"

namespace talus {

namespace {
constexpr char kMagic[9] = "TALUSCK1";
constexpr char kParticles[9] = "PARTICLS";
constexpr char kPairs[9] = "PAIRLIST";
constexpr char kState[9] = "RUNSTATE";
constexpr char kStand[9] = "STANDWIN";  // added with the standing rule (6d2fad5); older ones go from kState to kEnd
constexpr char kRevision[9] = "REVISION";  // added with engine revision 2 (36daeb9); absent before
constexpr char kMeanWin[9] = "MEANWIN2";  // engine revision 3 (2f16975), in phase Collapsing only
constexpr char kMeanWinFirst[9] = "MEANWIN.";  // its first layout, written by 0abfcfb only (for an hour)
constexpr char kEnd[9] = "ENDCKPT.";
}  // namespace

void Simulation::save(std::ostream& out) const {
  using namespace bin;
  put_tag(out, kMagic);
  put(out, canonical_text(params_));
  std::vector<double> pv;
  for (const auto& f : param_table()) pv.push_back(f.get(params_));
  put(out, pv);

  put_tag(out, kParticles);
  const Particles& p = p_;
  for (const auto* v : {&p.x, &p.z, &p.vx, &p.vz, &p.theta, &p.omega, &p.fx, &p.fz, &p.torque, &p.radius, &p.mass,
                        &p.inv_mass, &p.inv_inertia, &p.x0, &p.z0})
    put(out, *v);
  put(out, p.kind);
  put(out, p.id);

  put_tag(out, kPairs);
  const PairList::Raw r = pairs_.raw();
  put(out, r.first), put(out, r.second), put(out, r.xi), put(out, r.bonded);
  put(out, r.x_ref), put(out, r.z_ref), put(out, r.skin), put(out, static_cast<uint64_t>(r.rebuilds));

  put_tag(out, kState);
  put(out, column_);
  put(out, phase_), put(out, outcome_);
  put(out, failure_);
  put(out, time_), put(out, steps_), put(out, settle_steps_);
  put(out, bonds_made_), put(out, bonds_broken_), put(out, lost_);
  put(out, range_), put(out, forces_valid_);
  put(out, e_dissipated_), put(out, e_broken_), put(out, e_ref_);
  put(out, last_moving_), put(out, last_break_), put(out, max_overlap_step_);
  put_tag(out, kStand);
  put(out, stand_t_), put(out, stand_broken_), put(out, stand_x_), put(out, stand_z_);
  put_tag(out, kRevision);
  put(out, static_cast<int32_t>(released_revision_));
  if (phase_ == Phase::Collapsing) {  // (settled columns are shared with older binaries: nothing new there)
    put_tag(out, kMeanWin);
    put(out, mean_t_), put(out, mean_broken_), put(out, win_sum_x_), put(out, win_sum_z_), put(out, win_samples_);
    put(out, last_mean_x_), put(out, last_mean_z_);
  }
  put_tag(out, kEnd);
  if (!out) throw std::runtime_error("checkpoint: write failed");
}

Simulation Simulation::load(std::istream& in, int threads) {
  using namespace bin;
  expect_tag(in, kMagic);
  std::string canon;
  get(in, canon);
  std::vector<double> pv;
  get(in, pv);
  const auto& table = param_table();
  if (pv.size() != table.size()) throw std::runtime_error("checkpoint written by another version of Talus");
  Params params;
  for (std::size_t k = 0; k < table.size(); ++k) table[k].set(params, pv[k]);
  if (canonical_text(params) != canon) throw std::runtime_error("checkpoint parameters do not match their text");

  Simulation s(params, threads);
  expect_tag(in, kParticles);
  Particles& p = s.p_;
  for (auto* v : {&p.x, &p.z, &p.vx, &p.vz, &p.theta, &p.omega, &p.fx, &p.fz, &p.torque, &p.radius, &p.mass,
                  &p.inv_mass, &p.inv_inertia, &p.x0, &p.z0})
    get(in, *v);
  get(in, p.kind);
  get(in, p.id);
  for (const auto* v : {&p.z, &p.vx, &p.vz, &p.theta, &p.omega, &p.fx, &p.fz, &p.torque, &p.radius, &p.mass,
                        &p.inv_mass, &p.inv_inertia, &p.x0, &p.z0})
    if (v->size() != p.x.size()) throw std::runtime_error("checkpoint corrupt (particle arrays)");
  if (p.kind.size() != p.x.size() || p.id.size() != p.x.size())
    throw std::runtime_error("checkpoint corrupt (particle arrays)");
  p.reset_prediction();  // recomputed by the next half kick; sized here

  expect_tag(in, kPairs);
  PairList::Raw r;
  uint64_t rebuilds = 0;
  get(in, r.first), get(in, r.second), get(in, r.xi), get(in, r.bonded);
  get(in, r.x_ref), get(in, r.z_ref), get(in, r.skin), get(in, rebuilds);
  r.rebuilds = rebuilds;
  if (r.second.size() != r.first.size() || r.xi.size() != r.first.size() || r.bonded.size() != r.first.size() ||
      r.z_ref.size() != r.x_ref.size())  // (an x_ref of another size only asks for a rebuild)
    throw std::runtime_error("checkpoint corrupt (pair list sizes)");
  for (std::size_t q = 0; q < r.first.size(); ++q)
    if (r.first[q] < 0 || r.second[q] < 0 || std::size_t(r.first[q]) >= p.size() ||
        std::size_t(r.second[q]) >= p.size())
      throw std::runtime_error("checkpoint corrupt (pair list)");
  s.pairs_.restore(r, p.id);

  expect_tag(in, kState);
  get(in, s.column_);
  get(in, s.phase_), get(in, s.outcome_);
  get(in, s.failure_);
  get(in, s.time_), get(in, s.steps_), get(in, s.settle_steps_);
  get(in, s.bonds_made_), get(in, s.bonds_broken_), get(in, s.lost_);
  get(in, s.range_), get(in, s.forces_valid_);
  get(in, s.e_dissipated_), get(in, s.e_broken_), get(in, s.e_ref_);
  get(in, s.last_moving_), get(in, s.last_break_), get(in, s.max_overlap_step_);
  // The standing rule's window. A checkpoint from before the rule existed starts a window when loaded,
  // so that run may end at another time than it would have uninterrupted under the rule (the deposit
  // differs by less than R0/2: nothing moved more in the window that ended it).
  if (bin::next_tag_is(in, kStand)) {
    get(in, s.stand_t_), get(in, s.stand_broken_), get(in, s.stand_x_), get(in, s.stand_z_);
    if (s.stand_x_.size() != s.stand_z_.size()) throw std::runtime_error("checkpoint corrupt (standing window)");
  } else if (s.phase_ == Phase::Collapsing) {
    s.start_stand_window();
  }
  // The revision the run was released under. A checkpoint without it was written by revision 1: a run
  // it holds past its release keeps revision 1's release; one not yet released is released by this code.
  int32_t rev = 1;
  if (bin::next_tag_is(in, kRevision)) get(in, rev);
  if (rev < 1 || rev > kEngineRevision)
    throw std::runtime_error("checkpoint written by engine revision " + std::to_string(rev) + ", not 1.." +
                             std::to_string(kEngineRevision) + ": by a newer Talus, or corrupt");
  s.released_revision_ = (s.phase_ == Phase::Collapsing || s.phase_ == Phase::Finished) ? rev : kEngineRevision;
  // The standing rule's mean form. A checkpoint from before it holds no sums: its window starts when the
  // checkpoint is loaded (the end-point form's window goes on as saved), so such a run can end by the mean
  // form two windows after it was resumed, at the earliest.
  bool have_means = false;
  if (bin::next_tag_is(in, kMeanWin)) {
    get(in, s.mean_t_), get(in, s.mean_broken_), get(in, s.win_sum_x_), get(in, s.win_sum_z_);
    get(in, s.win_samples_), get(in, s.last_mean_x_), get(in, s.last_mean_z_);
    have_means = true;
  } else if (bin::next_tag_is(in, kMeanWinFirst)) {  // its window was the end-point form's, when whole
    bool whole = false;
    get(in, s.win_sum_x_), get(in, s.win_sum_z_), get(in, s.win_samples_), get(in, whole);
    get(in, s.last_mean_x_), get(in, s.last_mean_z_);
    s.mean_t_ = s.stand_t_, s.mean_broken_ = s.stand_broken_;
    have_means = whole;
  }
  if (have_means && (s.win_sum_z_.size() != s.win_sum_x_.size() || s.last_mean_z_.size() != s.last_mean_x_.size() ||
                     (!s.last_mean_x_.empty() && s.last_mean_x_.size() != s.win_sum_x_.size())))
    throw std::runtime_error("checkpoint corrupt (standing window means)");
  if (!have_means && s.phase_ == Phase::Collapsing) {
    s.start_mean_window();
    s.last_mean_x_.clear(), s.last_mean_z_.clear();
  }
  expect_tag(in, kEnd);
  return s;
}

}  // namespace talus
