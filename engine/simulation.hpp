// One column collapse: the driver loop of the engine. It reads like the protocol of
// docs/physics.md ("The scene"): build the grid and walls -> settle -> bond -> release the right wall ->
// step until at rest. Each phase can be paused between steps, checkpointed and resumed.
#pragma once
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "observer.hpp"
#include "pair_list.hpp"
#include "params.hpp"
#include "particles.hpp"
#include "step_view.hpp"
#include "stepper.hpp"
#include "stop_rule.hpp"

namespace talus {

// Resting: bonded and still inside both walls, coming to rest (release: after_rest; docs/physics.md).
enum class Phase : uint8_t { Empty = 0, Settling = 1, Settled = 2, Collapsing = 3, Finished = 4, Resting = 5 };

enum class Outcome : uint8_t {
  Paused = 0,         // the control hook asked to stop; call run() again to continue
  AtRest = 1,         // the collapse ended and the deposit is at rest
  Stable = 2,         // ended, but the column never collapsed (StopRule::collapsed(): docs/stop_rule.md)
  MaxTime = 3,        // still moving at max_tff: recorded as failed (timeout)
  Unstable = 4,       // the stability guard fired: see failure()
  LostParticles = 5,  // the deposit reached the floor's end (lone lost grains are only counted): see failure()
  SettleFailed = 6,   // the column did not come to rest within settle_max_tff
};
const char* outcome_name(Outcome o);
bool outcome_is_failure(Outcome o);

// Geometry of the column, measured after settling (L0, H0, a) and fixed at build (walls, floor).
struct Column {
  double L0 = 0;          // inner width between the walls [m] (left inner face at x = 0)
  double H0 = 0;          // settled height above the floor's top (z = 0) [m]
  double a = 0;           // H0 / L0 as measured
  double tau_ff = 0;      // sqrt(H0 / 2g) [s]
  double floor_end = 0;   // x of the floor's right end [m]; beyond it a particle is lost
  int64_t nx = 0, nz = 0; // grid columns and rows
};

// Energy terms [J]; their sum is conserved up to integration error (docs/measurements.md).
struct Energy {
  double kinetic = 0;      // translational + rotational, mobile particles
  double potential = 0;    // m g z, mobile particles, z = 0 at the floor's top
  double elastic = 0;      // 1/2 kn d^2 + 1/2 kt xi^2 over contacts
  double bond = 0;         // C * gap over intact bonds (constant-force potential)
  double dissipated = 0;   // work of the dashpot and of Coulomb sliding, since release
  double broken = 0;       // bond potential C * gap released at breaking, since release
  double total() const { return kinetic + potential + elastic + bond + dissipated + broken; }
};

// How the caller watches and pauses a run: on_tick every `tick_steps` steps; return false to pause.
struct RunControl {
  uint64_t tick_steps = 20000;
  std::function<bool(const class Simulation&)> on_tick;
};

class Simulation {
 public:
  explicit Simulation(const Params& params, int threads = 1);

  // The whole protocol from wherever the run is now (Empty, Settling, Settled, Collapsing).
  // Returns Paused when on_tick asks to stop, else the final outcome.
  Outcome run(const RunControl& control = {});

  // Phases one by one (run() calls these).
  void build_column();                          // Empty -> Settling
  Outcome settle(const RunControl& control);    // Settling -> Settled (or Paused/SettleFailed)
  // Settled -> Collapsing: bond, remove right wall, t = 0; or, with release: after_rest, Settled -> Resting:
  // bond only (collapse() then waits for rest inside the walls and removes the wall)
  void release();
  Outcome collapse(const RunControl& control);  // (Resting ->) Collapsing -> Finished (or Paused)

  // Advances n velocity-Verlet steps in the current phase, with no stop rule (tests, bench).
  void step(uint64_t n);

  // Reuse of a settled column for another run (only in phase Settled): takes the parameters
  // that act after settling (bo, rc_ratio, stop rule, guard). Throws std::invalid_argument
  // if `p` differs from the current parameters in anything that shapes the settled column.
  void adopt_params(const Params& p);
  void set_threads(int threads);
  void add_observer(Observer* obs) { observers_.push_back(obs); }

  // State for observers, analysis and tests.
  const Params& params() const { return params_; }
  const Particles& particles() const { return p_; }
  const PairList& pairs() const { return pairs_; }
  const Column& column() const { return column_; }
  Phase phase() const { return phase_; }
  Outcome outcome() const { return outcome_; }
  const std::string& failure() const { return failure_; }  // cause and fix, when failed
  double time() const { return time_; }                    // since release (t = 0), or since start of settling
  uint64_t steps() const { return steps_; }                // steps of the current phase
  uint64_t settle_steps() const { return settle_steps_; }
  int64_t bonds_made() const { return bonds_made_; }
  int64_t bonds_intact() const { return bonds_made_ - bonds_broken_; }
  int64_t lost() const { return lost_; }
  Energy energy() const;
  int threads() const { return stepper_.threads(); }
  // The rule that ended a collapse that came to an end, as the store records it (RunResult::ended_by):
  // "rest", "settled", "standing" or "hold" (engine/stop_rule.hpp); "" while running or when the run failed.
  const char* ended_by() const {
    if (outcome_ != Outcome::AtRest && outcome_ != Outcome::Stable) return "";
    return stop_reason_name(ended_by_);
  }
  // hold_tff runs: when each stop rule would first have ended the run, "rule=t/tau_ff;..." ("" if none fired)
  std::string rule_log() const { return stop_.log(); }
  // The measures the stop rule reads (analysis/recorder.cpp's CollapseRecorder is one); without a probe
  // the engine's own proxies serve (engine_measures()). Not owned; must outlive the collapse.
  void set_outcome_probe(const OutcomeProbe* probe) { probe_ = probe; }
  OutcomeMeasures engine_measures() const;
  const StopRule& stop_rule() const { return stop_; }
  // What steps the state: its load balance, scratch buffers and timers (bench, tests).
  const Stepper& stepper() const { return stepper_; }
  Stepper& stepper() { return stepper_; }
  // The engine revision this run was released under (kEngineRevision, or an older one when the run was
  // resumed from a checkpoint written after an older release).
  int engine_revision() const { return released_revision_; }

  // Test hooks: place particles by hand (phase becomes Collapsing at t = 0, no walls).
  Particles& particles_mut() { return p_; }
  PairList& pairs_mut() { return pairs_; }
  void begin_free_run();  // for hand-made scenes: bond, and start stepping as a collapse (t = 0)
  // Whether the model choices are in force (from bonding on; before, the spring and the contact cap).
  bool model_in_force() const { return model_on_; }

  // Complete state, bitwise: particles, pairs with springs and bonds, time, counters, rule state.
  void save(std::ostream& out) const;
  static Simulation load(std::istream& in, int threads = 1);

 private:
  // Simulation::load's steps (engine/checkpoint.cpp), in the order of the file's sections.
  static Params load_params(std::istream& in);
  void load_particles(std::istream& in);
  PairList::Raw load_pairs(std::istream& in);
  void load_run_state(std::istream& in, const PairList::Raw& r);
  // Up to n velocity-Verlet steps in one parallel region (engine/stepper.hpp); stops early after a step
  // whose largest overlap exceeds overlap_limit. Returns the steps done.
  uint64_t advance(uint64_t n, double overlap_limit = std::numeric_limits<double>::infinity());
  // The steps until the next stop-rule check, observer sample or tick, at most `most`.
  uint64_t steps_to_next_event(uint64_t check_every, uint64_t tick_every, uint64_t most) const;
  StepView view();                      // what the stepper steps: this state, lent for one call
  void compute_forces();                // of the present state, nothing moved (Stepper::evaluate)
  void rebuild_pairs();
  double interaction_range() const;     // R_c once bonded, else 0 (contacts only)
  void bond();                          // the bonds, and the model choices from now on
  void remove_right_wall();             // and measure the released column (L0, H0, a, tau_ff)
  void start_collapse();                // t = 0 of the collapse: the budget, the stop rule, its corner
  Outcome rest_in_walls(const RunControl& control);  // Resting -> Collapsing, by the settling criterion
  // Steps with checks every 0.05 tau until at rest (rms speed below settle_rest_velocity sqrt(g R0) after
  // at least tau): AtRest, Paused, Unstable or SettleFailed (with `what` in the message).
  Outcome until_at_rest(const RunControl& control, double tau, const char* what);
  std::vector<int32_t> corner_grains() const;  // the stop rule's corner (StopRule::kCornerGrains)
  StopRule::Check stop_check() const;   // the present state, as the stop rule reads it
  // true, with the cause and fix in failure_, when the state has blown up (NaN, overlap, energy growth)
  bool record_blow_up(double scale_height);
  // freezes grains past the floor's end as lost (their bonds count as broken); true, with the cause in
  // failure_, when the deposit itself spilled off the floor
  bool freeze_lost_grains();
  double rms_speed() const;             // over mobile particles
  void notify_observers();
  void finish(Outcome o);
  uint64_t check_steps(double tau) const;  // steps between stop-rule checks: StopRule::kCheckTff tau

  Params params_;
  Particles p_;
  PairList pairs_;
  Column column_;
  Phase phase_ = Phase::Empty;
  Outcome outcome_ = Outcome::Paused;
  std::string failure_;
  double time_ = 0;
  uint64_t steps_ = 0, settle_steps_ = 0;
  int64_t bonds_made_ = 0, bonds_broken_ = 0, lost_ = 0;
  double range_ = 0;                   // listed interaction range beyond contact
  bool forces_valid_ = false;          // fx, fz, torque hold the forces of the current state
  bool model_on_ = false;              // model_in_force()
  double e_dissipated_ = 0, e_broken_ = 0;   // accumulated since the phase began
  double e_ref_ = 0;                   // total energy at the start of the phase, for the guard
  StopRule stop_;                      // when the collapse is over (made at release, checkpointed)
  const OutcomeProbe* probe_ = nullptr;
  StopReason ended_by_ = StopReason::None;   // the rule that ended the collapse (not checkpointed: it ends the run)
  int released_revision_ = kEngineRevision;  // engine_revision()
  double max_overlap_step_ = 0;        // largest overlap of the last force computation
  std::vector<Observer*> observers_;
  std::vector<uint64_t> next_obs_;     // next sample step of each observer
  Stepper stepper_;                    // steps the state above (its own: the balance, the scratch)
};

}  // namespace talus
