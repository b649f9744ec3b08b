// When a collapse is over: the one place that decides it (docs/stop_rule.md gives the measurements
// behind each window and tolerance). The rule looks at the run every check_tff tau_ff and ends it by
// one of these rules, the first that holds:
//   rest      the column collapsed, and the rms speed stayed below rest_velocity sqrt(g R0), with no
//             bond broken, for quiet_tff (a granular deposit at rest);
//   settled   the column collapsed (at least stable_fraction of its volume moved more than 10 R0), and
//             over the last settle_window_tff every measure of the outcome stayed within its tolerance
//             of its present value: eta within tol_eta, H within tol_height H0, Phi within tol_phi,
//             the number of fragments within tol_fragments of itself (a brittle deposit that rings);
//   standing  the column has not collapsed, and over the last stand_window_tff no bond broke, every
//             measure stayed within its tolerance and its free corner did not creep (the median
//             displacement of its kCornerGrains top-right grains within tol_creep R0): a column that
//             stands; the long window is what keeps a column that fails after a static period from being
//             ended before it fails, and the creep measure one that creeps towards failure;
//   hold      hold_tff > 0 (measurement): the run ends at hold_tff exactly, the others are only logged;
// and max_time (a failure) when none held by max_tff; but a column that has not collapsed and stood
// unchanged, with no bond broken, over the settle window when max_tff comes is ended `standing`.
// The outcome is measured by an OutcomeProbe (analysis/recorder.cpp: the same definitions as the
// deposit's); without one, by the engine's own proxies (hand-made scenes in tests).
#pragma once
#include <array>
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace talus {

struct Params;
class Simulation;

// The measured outcome of a run at one check.
struct OutcomeMeasures {
  double front = 0;       // x_f of the main mass, from the left wall's inner face [m]
  double height = 0;      // H: largest z + R over mobile grains, above the floor [m]
  double phi = std::numeric_limits<double>::quiet_NaN();  // Phi of the displaced grains (NaN while none is)
  double displaced = 0;   // volume fraction of mobile grains displaced more than 10 R0 since release
  int64_t fragments = 0;  // bond-connected fragments, singletons included
};

class OutcomeProbe {
 public:
  virtual ~OutcomeProbe() = default;
  virtual OutcomeMeasures measure(const Simulation& sim) const = 0;
};

enum class StopReason : uint8_t { None = 0, Rest = 1, Settled = 2, Standing = 3, Hold = 4, MaxTime = 5 };
const char* stop_reason_name(StopReason r);  // "rest", "settled", "standing", "hold", "max_time", ""

// The outcome's tolerances of the stop rule (tol_eta, tol_height, tol_phi, tol_fragments).
struct OutcomeTolerances {
  double eta = 0, height = 0, phi = 0, fragments = 0;
  static OutcomeTolerances of(const Params& p);
  // Two outcomes agree: the front within eta L0, the height within height H0 (no test where L0 or H0 is
  // unknown, <= 0), Phi within phi (NaN while nothing is displaced: NaN and NaN agree, NaN and a number do
  // not), the fragments within `fragments` of the later count. What the settled and standing windows read,
  // and where `talus profile` starts a run's tail (study/run/run_profile.hpp).
  bool agree(const OutcomeMeasures& then, const OutcomeMeasures& now, double L0, double H0) const;
};

class StopRule {
 public:
  static constexpr double kCheckTff = 0.05;       // a check every 0.05 tau_ff
  static constexpr double kDisplacedRadii = 10;   // "displaced": moved more than 10 R0 since release
  static constexpr int kCornerGrains = 7;         // the free corner: the top-right grains at release

  StopRule() = default;
  // The constants come from the run's parameters; tau_ff, L0 and H0 from its column.
  StopRule(const Params& p, double tau_ff, double L0, double H0);

  struct Check {
    double t = 0;          // time since release [s]
    double rms = 0;        // rms speed of mobile grains [m/s]
    int64_t broken = 0;    // bonds broken since release
    OutcomeMeasures m;
    // the positions of the corner grains (corner_ids(), in that order) [m]; NaN where unknown
    std::array<double, kCornerGrains> cx{}, cz{};
  };
  // One check, in time order; says which rule ends the run now (None: go on).
  StopReason check(const Check& c);

  // Whether the column collapsed, by the last check's measures (a column that did not is `stable`).
  bool collapsed() const { return collapsed_; }
  // hold runs: when each rule would first have ended the run, "rest=12.300;settled=20.150" [tau_ff].
  std::string log() const;
  double max_tff() const { return max_tff_; }
  // The permanent ids of the grains whose creep the standing rule reads (the caller picks them at release
  // and puts their positions in each Check); none, and the rule reads no creep.
  void set_corner(std::vector<int32_t> ids) { corner_ = std::move(ids); }
  const std::vector<int32_t>& corner_ids() const { return corner_; }
  // The creep between two checks: the median over the corner grains of their displacement [m] (0 if unknown).
  double creep(const Check& then, const Check& now) const;

  void save(std::ostream& out) const;
  void load(std::istream& in);  // throws std::runtime_error on a truncated or foreign stream

 private:
  bool within_tolerance(const Check& then, const Check& now) const;
  bool window_holds(double window, bool standing, const Check& now) const;

  // constants
  double tau_ = 0, L0_ = 0, H0_ = 0;
  double v_rest_ = 0, quiet_tff_ = 0, settle_tff_ = 0, stand_tff_ = 0, max_tff_ = 0, hold_tff_ = 0;
  OutcomeTolerances tol_;
  double stable_fraction_ = 0;
  double creep_limit_ = 0;                   // tol_creep R0 [m]
  std::vector<int32_t> corner_;
  // state
  double last_moving_ = 0, last_break_ = 0;  // rest: the last time the run was not quiet [s]
  int64_t last_broken_ = 0;
  bool collapsed_ = false;
  std::deque<Check> window_;                 // the checks of the last max(settle, stand) window
  double first_fired_[4] = {-1, -1, -1, -1}; // by StopReason - 1 (rest, settled, standing, hold) [tau_ff]
};

}  // namespace talus
