// Run parameters of the engine, with the paper's defaults (Langlois et al. 2015, Table 3),
// and the table that names, types and bounds each of them for the YAML and the command line.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace talus {
// The engine's revision: bumped whenever the same inputs give other results, so that a store can say
// which physics each run ran under (docs/store.md keeps the history). 1: up to session 4. 2: the release
// keeps each settled contact's tangential spring in its own contact (session 5; docs/physics.md).
// 3: the standing rule's mean form can also end a collapse, after two windows (session 6): runs that
// lasted less than 20 quiet_tff end as under revision 2; `ended_by` names the rule that ended each run.
// A run is labelled with the revision it was released under (checkpoints carry it): revision 2 changed
// only the release, and a run resumed under revision 3 can end by the new rule whatever its label (its
// `ended_by` says so). A revision that changes the collapse or the settling must also refuse, or
// relabel, checkpoints and settled columns of older revisions (settle_id does not include the revision).
// Revision 4 (session 8) changed only the order in which the energy budget's sums add up (their last bits;
// the guard's energy-growth test reads them, so an outcome on the knife edge of its threshold could flip).
constexpr int kEngineRevision = 4;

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
  double rest_velocity = 1e-2;        // collapse at rest when rms speed < this * sqrt(g R0)
  double quiet_tff = 3.0;             // ... and no bond broke for this many tau_ff
  double max_tff = 400.0;             // guard: stop at this time (outcome max_time)

  // --- stability guard ---------------------------------------------------------------
  double max_overlap_ratio = 0.1;     // overlap beyond this * R0 is a blow-up
  double energy_growth_tol = 0.02;    // mechanical energy above E_ref by this * m0 g H0 N

  // --- derived quantities (DESIGN §2) ------------------------------------------------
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

// Canonical text ("name=value\n", every parameter that shapes the settled column, %.17g):
// two runs with equal signatures share one settled column.
std::string settle_signature(const Params& p);
// Canonical text of all parameters, in table order.
std::string canonical_text(const Params& p);

// The paper's runout law for the granular case (eq. 8), used to size the floor.
double eta0_paper(double a);

}  // namespace talus
