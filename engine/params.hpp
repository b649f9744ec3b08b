// Run parameters of the engine, with the paper's defaults (Langlois et al. 2015, Table 3),
// and the table that names, types and bounds each of them for the YAML and the command line.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace talus {
// The engine's revision: bumped whenever the same inputs give other results, so that a store can say
// which physics each run ran under (docs/store.md keeps the history of revisions). A run is labelled
// with the revision it was released under (checkpoints carry it). Revision 5 replaced the stop rule
// (engine/stop_rule.hpp): checkpoints of a collapse under revisions 1-4 are refused with a message (the
// run restarts from its settled column, which still loads: settling did not change).
constexpr int kEngineRevision = 5;

// The words of the model choices (Params::tangential_law, release, friction_cap), by index.
constexpr int64_t kSpringLaw = 0, kPaperLaw = 1;
constexpr int64_t kReleaseAtBonding = 0, kReleaseAfterRest = 1;
constexpr int64_t kCapContact = 0, kCapNet = 1;

struct Params {
  // --- scene -------------------------------------------------------------------------
  int64_t particles = 10000;   // N, mobile particles
  double a = 1.0;              // target aspect ratio H0/L0 of the *settled* column
  int64_t seed = 1;            // radius stream
  double radius = 0.5;         // R0 [m]
  double polydispersity = 0.15;// delta: R uniform in [R0(1-delta), R0(1+delta)]
  double density = 2500.0;     // rho_s [kg/m^3]
  double gravity = 9.81;       // g [m/s^2]
  double floor_margin = 1.5;   // floor length = L0 (1 + margin * eta0(a)) + 10 R0
  double packing = 0.75;       // expected settled height / grid height, to aim at the target a

  // --- contact law -------------------------------------------------------------------
  double kn = 1.0e10;          // normal stiffness [N/m]
  double kt_ratio = 2.0 / 7.0; // k_t / k_n
  double restitution = 0.45;   // e for an m0 particle on an immobile one; sets gamma
  double friction = 0.6;       // mu

  // --- bonds -------------------------------------------------------------------------
  double bo = 0.0;             // Bond number C / (m0 g)
  double rc_ratio = 0.25;      // bond range R_c / R0

  // --- numerics ----------------------------------------------------------------------
  double dt_factor = 0.01;     // dt = dt_factor * tau_c
  double skin = 0.2;           // Verlet skin / R0

  // --- protocol ----------------------------------------------------------------------
  double settle_rest_velocity = 1e-3; // settled when rms speed < this * sqrt(g R0)
  double settle_max_tff = 40.0;       // settling gives up (error) after this many tau_ff
  // the stop rule (engine/stop_rule.hpp, docs/stop_rule.md)
  double rest_velocity = 1e-2;        // rest: rms speed < this * sqrt(g R0) ...
  double quiet_tff = 3.0;             // ... and no bond broken, for this many tau_ff
  double settle_window_tff = 5.0;     // settled: the outcome within its tolerances over this many tau_ff
  double stand_window_tff = 40.0;     // standing: the same, and no bond broken, for a column not collapsed
  double tol_eta = 0.02;              // tolerance of the runout eta
  double tol_height = 0.01;           // tolerance of the height H, in H0
  double tol_phi = 0.007;             // tolerance of Phi
  double tol_fragments = 0.01;        // tolerance of the number of fragments, relative
  double stable_fraction = 0.02;      // collapsed: at least this volume fraction displaced more than 10 R0
  double max_tff = 400.0;             // guard: stop at this time (outcome max_time)
  double hold_tff = 0.0;              // measurement: > 0 runs the collapse exactly this long, whatever the stop rule

  // --- stability guard ---------------------------------------------------------------
  double max_overlap_ratio = 0.1;     // overlap beyond this * R0 is a blow-up
  double energy_growth_tol = 0.02;    // mechanical energy above E_ref by this * m0 g H0 N

  // --- model choices (docs/physics.md, "Model choices"): each a word of param_choices(), held as its index;
  // they act from bonding on (the column always settles with the spring and the contact cap) ---------------
  int64_t tangential_law = kSpringLaw;  // kSpringLaw (Cundall-Strack) or kPaperLaw (eqs. 2-3 read literally)
  int64_t release = kReleaseAtBonding;  // kReleaseAtBonding or kReleaseAfterRest (bond, rest in the walls, release)
  int64_t friction_cap = kCapContact;   // kCapContact (mu fn) or kCapNet (mu max(fn - C, 0) for a bonded pair)
  // the stop rule's creep measure (docs/stop_rule.md): a column whose free corner moved more than this * R0
  // over the stand window is not standing
  double tol_creep = 1e-3;

  // --- derived quantities (docs/physics.md) -------------------------------------------
  double m0() const;          // mass of a particle of radius R0
  double beta() const;        // -ln e / sqrt(pi^2 + ln^2 e)
  double gamma() const;       // 2 beta sqrt(m0 kn)
  double tau_c() const;       // pi sqrt(m0/kn) / sqrt(1 - beta^2)
  double dt() const;          // dt_factor * tau_c
  double kt() const;          // kt_ratio * kn
  double bond_force() const;  // C = Bo m0 g
  double bond_range() const;  // R_c
  double skin_length() const; // skin * R0
  double r_max() const;       // R0 (1 + delta)

  // Returns "" when all parameters are in range, else the first violation ("kn must be > 0").
  std::string check() const;
};

// "" when v is acceptable for a parameter with these bounds, else the reason.
std::string check_param_value(double v, bool integer, double min, double max, bool min_open);

// One named parameter of a parameter struct S: how YAML and `--set` read, check and describe it.
// Values travel as double (integers are exact up to 2^53).
template <class S>
struct ParamField {
  std::string name;
  bool integer;               // an integer, not a real
  double min, max;            // allowed range [min, max]
  bool min_open;              // true: value must be > min, not >= min
  std::string unit;
  std::string description;
  std::function<double(const S&)> get;
  std::function<void(S&, double)> set;
  // "" when v is acceptable, else why not ("must be > 0", "must be an integer").
  std::string check(double v) const { return check_param_value(v, integer, min, max, min_open); }
};
using ParamInfo = ParamField<Params>;

const std::vector<ParamInfo>& param_table();
const ParamInfo* find_param(const std::string& name);
// A choice parameter's words, its value being the index of its word ("spring", "paper"), or nullptr.
const std::vector<std::string>* param_choices(const std::string& name);
// Parameters added after the run ids of earlier runs were made: at their default they are left out of the
// canonical texts (canonical_text here, RunSpec::canonical in study/), so those ids stay.
bool omitted_at_default(const std::string& name);
// "value" as the canonical texts write it: a choice's word, an integer as an integer, a real with %.17g.
std::string param_value_text(const std::string& name, bool integer, double v);
// The value of a parameter's text as param_value_text writes it (a choice's word or a number); false if not one.
bool parse_param_value(const std::string& name, const std::string& text, double& v);

// Canonical text ("name=value\n", every parameter that shapes the settled column, %.17g):
// two runs with equal signatures share one settled column.
std::string settle_signature(const Params& p);
// Canonical text of all parameters, in table order.
std::string canonical_text(const Params& p);

// The paper's runout law for the granular case (eq. 8): eta0 = 2.5 a for a <= 3, 3.6 a^0.7 above.
// The engine sizes the floor with it; analysis compares its fits with it (the one C++ definition).
double eta0_paper(double a);

}  // namespace talus
