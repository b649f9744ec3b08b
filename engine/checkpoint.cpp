// Checkpoint and restore of the complete state: a restored run continues bitwise as if it had
// never stopped (particles in their current slots, the pair list verbatim with springs and
// bonds, forces of the current step, counters and stop-rule state). Observers save themselves.
#include <array>
#include <cstdlib>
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
constexpr char kStand[9] = "STANDWIN";     // the stop rule of revisions 1-4 (its end-point window)
constexpr char kRevision[9] = "REVISION";  // absent from checkpoints of revision 1
constexpr char kRuleState[9] = "RULESTAT"; // the stop rule of revision 5 on (engine/stop_rule.hpp)
constexpr char kLastForce[9] = "LASTFORC"; // the paper's law only: each pair's last tangential force
constexpr char kEnd[9] = "ENDCKPT.";

// One list of each block's fields, in their order in a checkpoint, that save and load both walk.
template <class P>
auto particle_arrays(P& p) {  // (P: Particles or const Particles)
  return std::array{&p.x,    &p.z,      &p.vx,     &p.vz,       &p.theta,       &p.omega, &p.fx, &p.fz,
                    &p.torque, &p.radius, &p.mass, &p.inv_mass, &p.inv_inertia, &p.x0,    &p.z0};
}
template <class Raw, class F>
void pair_arrays(Raw& r, F&& each) {  // (the rebuild count follows them)
  each(r.first), each(r.second), each(r.xi), each(r.bonded), each(r.x_ref), each(r.z_ref), each(r.skin);
}
}  // namespace

// The run state's fields (members of Simulation). `unused` stands where revisions 1-4 kept the rest
// rule's times: the layout stays.
#define TALUS_RUN_STATE(each)                                                                                  \
  each(column_) each(phase_) each(outcome_) each(failure_) each(time_) each(steps_) each(settle_steps_)       \
  each(bonds_made_) each(bonds_broken_) each(lost_) each(range_) each(forces_valid_) each(e_dissipated_)     \
  each(e_broken_) each(e_ref_) each(unused) each(unused) each(max_overlap_step_)

void Simulation::save(std::ostream& out) const {
  using namespace bin;
  put_tag(out, kMagic);
  put(out, canonical_text(params_));
  // Where the first checkpoints kept the parameters by position (they are read by name, from the text):
  // an empty list keeps the layout, so that every checkpoint, of any version, reads the same.
  put(out, std::vector<double>{});

  put_tag(out, kParticles);
  const Particles& p = p_;
  for (const auto* v : particle_arrays(p)) put(out, *v);
  put(out, p.kind);
  put(out, p.id);

  put_tag(out, kPairs);
  const PairList::Raw r = pairs_.raw();
  pair_arrays(r, [&](const auto& v) { put(out, v); });
  put(out, static_cast<uint64_t>(r.rebuilds));
  if (!r.ftl.empty()) put_tag(out, kLastForce), put(out, r.ftl);

  put_tag(out, kState);
  const double unused = 0;
#define TALUS_PUT(v) put(out, v);
  TALUS_RUN_STATE(TALUS_PUT)
#undef TALUS_PUT
  put_tag(out, kRevision);
  put(out, static_cast<int32_t>(released_revision_));
  if (phase_ == Phase::Collapsing) {  // (a settled column has no rule state: it loads in any revision)
    put_tag(out, kRuleState);
    stop_.save(out);
  }
  put_tag(out, kEnd);
  if (!out) throw std::runtime_error("checkpoint: write failed");
}

// The parameters by name, from their text: a checkpoint written before a parameter was added loads
// with that parameter's default (only parameters that act after settling were ever added).
Params Simulation::load_params(std::istream& in) {
  using namespace bin;
  expect_tag(in, kMagic);
  std::string canon;
  get(in, canon);
  std::vector<double> by_position;  // (the first checkpoints' parameters by position: not read)
  get(in, by_position);
  Params params;
  std::size_t at = 0;
  while (at < canon.size()) {
    const std::size_t eol = canon.find('\n', at), eq = canon.find('=', at);
    if (eol == std::string::npos || eq == std::string::npos || eq > eol)
      throw std::runtime_error("checkpoint corrupt (parameter text)");
    const std::string name = canon.substr(at, eq - at);
    const ParamInfo* f = find_param(name);
    if (!f) throw std::runtime_error("checkpoint written by another version of Talus (unknown parameter '" + name + "')");
    const std::string value = canon.substr(eq + 1, eol - eq - 1);
    double v = 0;
    if (!parse_param_value(name, value, v)) throw std::runtime_error("checkpoint corrupt (parameter " + name + ")");
    f->set(params, v);
    at = eol + 1;
  }
  return params;
}

void Simulation::load_particles(std::istream& in) {
  using namespace bin;
  expect_tag(in, kParticles);
  Particles& p = p_;
  for (auto* v : particle_arrays(p)) get(in, *v);
  get(in, p.kind);
  get(in, p.id);
  for (const auto* v : particle_arrays(p))
    if (v->size() != p.x.size()) throw std::runtime_error("checkpoint corrupt (particle arrays)");
  if (p.kind.size() != p.x.size() || p.id.size() != p.x.size())
    throw std::runtime_error("checkpoint corrupt (particle arrays)");
  p.reset_prediction();  // recomputed by the next half kick; sized here
}

PairList::Raw Simulation::load_pairs(std::istream& in) {
  using namespace bin;
  expect_tag(in, kPairs);
  PairList::Raw r;
  uint64_t rebuilds = 0;
  pair_arrays(r, [&](auto& v) { get(in, v); });
  get(in, rebuilds);
  r.rebuilds = rebuilds;
  if (bin::next_tag_is(in, kLastForce)) {
    get(in, r.ftl);
    if (r.ftl.size() != 2 * r.first.size()) throw std::runtime_error("checkpoint corrupt (pair list sizes)");
  }
  if (r.second.size() != r.first.size() || r.xi.size() != r.first.size() || r.bonded.size() != r.first.size() ||
      r.z_ref.size() != r.x_ref.size())  // (an x_ref of another size only asks for a rebuild)
    throw std::runtime_error("checkpoint corrupt (pair list sizes)");
  for (std::size_t q = 0; q < r.first.size(); ++q)
    if (r.first[q] < 0 || r.second[q] < 0 || std::size_t(r.first[q]) >= p_.size() ||
        std::size_t(r.second[q]) >= p_.size())
      throw std::runtime_error("checkpoint corrupt (pair list)");
  pairs_.restore(r, p_.id);
  return r;
}

void Simulation::load_run_state(std::istream& in, const PairList::Raw& r) {
  using namespace bin;
  expect_tag(in, kState);
  double unused = 0;
#define TALUS_GET(v) get(in, v);
  TALUS_RUN_STATE(TALUS_GET)
#undef TALUS_GET
  // A collapse checkpointed under revisions 1-4 holds the old stop rule's windows, which this rule cannot
  // continue: it is refused, and the run starts again from its settled column (study/run/run_job.cpp).
  if (phase_ == Phase::Collapsing && bin::next_tag_is(in, kStand))
    throw std::runtime_error("this collapse was checkpointed under engine revision 4 or older, whose stop rule was "
                             "replaced in revision 5 (docs/stop_rule.md); the run restarts from its settled column");
  // the model choices act from bonding on: in the bonded phases (engine/simulation.hpp)
  model_on_ = phase_ == Phase::Collapsing || phase_ == Phase::Resting;
  if (model_on_ && params_.tangential_law == kPaperLaw && r.ftl.size() != 2 * r.first.size())
    throw std::runtime_error("checkpoint corrupt (no last tangential forces for the paper's law)");
}

Simulation Simulation::load(std::istream& in, int threads) {
  using namespace bin;
  Simulation s(load_params(in), threads);
  s.load_particles(in);
  const PairList::Raw r = s.load_pairs(in);
  s.load_run_state(in, r);
  if (s.phase_ != Phase::Collapsing) {  // skip what older revisions wrote after the state (settled columns)
    for (;;) {
      if (bin::next_tag_is(in, kRevision)) {
        int32_t rev = 0;
        get(in, rev);
      } else if (bin::next_tag_is(in, kStand)) {
        double t = 0;
        int64_t b = 0;
        std::vector<double> x, z;
        get(in, t), get(in, b), get(in, x), get(in, z);
      } else {
        break;
      }
    }
    s.released_revision_ = kEngineRevision;
  } else {
    int32_t rev = 1;
    if (bin::next_tag_is(in, kRevision)) get(in, rev);
    if (rev < 5 || rev > kEngineRevision)
      throw std::runtime_error("checkpoint written by engine revision " + std::to_string(rev) + ", not 5.." +
                               std::to_string(kEngineRevision) + ": by another Talus, or corrupt");
    s.released_revision_ = rev;
    if (!bin::next_tag_is(in, kRuleState)) throw std::runtime_error("checkpoint corrupt (no stop rule state)");
    s.stop_.load(in);
  }
  expect_tag(in, kEnd);
  return s;
}

#undef TALUS_RUN_STATE

}  // namespace talus
