#include "params.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace talus {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double Params::m0() const { return 4.0 / 3.0 * kPi * radius * radius * radius * density; }
double Params::beta() const {
  const double l = std::log(restitution);
  return -l / std::sqrt(kPi * kPi + l * l);
}
double Params::gamma() const { return 2.0 * beta() * std::sqrt(m0() * kn); }
double Params::tau_c() const {
  const double b = beta();
  return kPi * std::sqrt(m0() / kn) / std::sqrt(1.0 - b * b);
}
double Params::dt() const { return dt_factor * tau_c(); }
double Params::kt() const { return kt_ratio * kn; }
double Params::bond_force() const { return bo * m0() * gravity; }
double Params::bond_range() const { return rc_ratio * radius; }
double Params::skin_length() const { return skin * radius; }
double Params::r_max() const { return radius * (1.0 + polydispersity); }

std::string check_param_value(double v, bool integer, double min, double max, bool min_open) {
  char buf[160];
  if (!std::isfinite(v)) return "must be a finite number";
  if (integer && v != std::floor(v)) return "must be an integer";
  const bool low = min_open ? !(v > min) : !(v >= min);
  if (low || v > max) {
    std::snprintf(buf, sizeof buf, "%.17g is outside its range %s%.6g, %.6g]", v, min_open ? "(" : "[",
                  min, max);
    return buf;
  }
  return "";
}

std::string Params::check() const {
  for (const auto& f : param_table()) {
    const std::string why = f.check(f.get(*this));
    if (!why.empty()) return f.name + " " + why;
  }
  // A bond pulls its two grains into each other until the spring balances it: overlap C / kn. Past the
  // guard's overlap limit every bonded column would be stopped as a blow-up at its first step, so say it
  // here, before anything runs (docs/stability.md, "Large Bo").
  const double bonded_overlap = bond_force() / kn;
  if (bonded_overlap > max_overlap_ratio * radius) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "bo %g with kn %g pulls bonded grains %.3g R0 into each other (C / kn), past the stability "
                  "guard's max_overlap_ratio %g: lower bo below %.4g or raise kn above %.4g N/m",
                  bo, kn, bonded_overlap / radius, max_overlap_ratio, max_overlap_ratio * radius * kn / (m0() * gravity),
                  bond_force() / (max_overlap_ratio * radius));
    return buf;
  }
  return "";
}

const std::vector<ParamInfo>& param_table() {
  // name, integer, min, max, min_open, unit, description, get, set
#define TALUS_P(field, isint, lo, hi, open, unit, desc)                                       \
  ParamInfo {                                                                                \
    #field, isint, lo, hi, open, unit, desc, [](const Params& p) { return double(p.field); }, \
        [](Params& p, double v) { p.field = static_cast<decltype(p.field)>(v); }             \
  }
  static const std::vector<ParamInfo> table = {
      TALUS_P(particles, true, 1, 1e7, false, "-", "N, number of mobile particles"),
      TALUS_P(a, false, 0, 100, true, "-", "target aspect ratio H0/L0 of the settled column"),
      TALUS_P(seed, true, 0, 9007199254740992.0, false, "-", "seed of the radius stream"),
      TALUS_P(radius, false, 0, 1e3, true, "m", "R0, mean particle radius"),
      TALUS_P(polydispersity, false, 0, 0.9, false, "-", "delta: radii uniform in [R0(1-delta), R0(1+delta)]"),
      TALUS_P(density, false, 0, 1e5, true, "kg/m^3", "rho_s, solid density"),
      TALUS_P(gravity, false, 0, 1e3, false, "m/s^2", "g, acceleration of gravity"),
      TALUS_P(floor_margin, false, 0.1, 20, false, "-", "floor length L0 (1 + margin eta0(a)) + 10 R0"),
      TALUS_P(packing, false, 0.3, 1, true, "-", "expected settled height over grid height (aims the target a)"),
      TALUS_P(kn, false, 0, 1e15, true, "N/m", "normal stiffness k_n"),
      TALUS_P(kt_ratio, false, 0, 10, false, "-", "k_t / k_n"),
      TALUS_P(restitution, false, 0, 1, true, "-", "restitution e of an m0 particle on an immobile one"),
      TALUS_P(friction, false, 0, 10, false, "-", "mu, Coulomb friction coefficient"),
      TALUS_P(bo, false, 0, 1e6, false, "-", "Bond number C/(m0 g)"),
      TALUS_P(rc_ratio, false, 0, 2, false, "-", "bond range R_c / R0"),
      TALUS_P(dt_factor, false, 0, 1, true, "-", "time step dt / tau_c"),
      TALUS_P(skin, false, 0, 5, true, "-", "Verlet skin / R0"),
      TALUS_P(settle_rest_velocity, false, 0, 1, true, "-", "settled when rms speed < this sqrt(g R0)"),
      TALUS_P(settle_max_tff, false, 0, 1e4, true, "-", "settling gives up after this many tau_ff"),
      TALUS_P(rest_velocity, false, 0, 1, true, "-", "stop rule, rest: rms speed below this sqrt(g R0) ..."),
      TALUS_P(quiet_tff, false, 0, 1e3, true, "-", "... with no bond broken, for this many tau_ff"),
      TALUS_P(settle_window_tff, false, 0, 1e4, true, "-",
              "stop rule, settled: the outcome within its tolerances over this many tau_ff"),
      TALUS_P(stand_window_tff, false, 0, 1e5, true, "-",
              "stop rule, standing: the same and no bond broken over this many tau_ff (column not collapsed)"),
      TALUS_P(tol_eta, false, 0, 100, true, "-", "stop rule: tolerance of the runout eta"),
      TALUS_P(tol_height, false, 0, 1, true, "-", "stop rule: tolerance of the height H, in H0"),
      TALUS_P(tol_phi, false, 0, 1, true, "-", "stop rule: tolerance of Phi"),
      TALUS_P(tol_fragments, false, 0, 1, false, "-", "stop rule: tolerance of the number of fragments, relative"),
      TALUS_P(stable_fraction, false, 0, 1, true, "-",
              "collapsed (not stable): at least this volume fraction displaced more than 10 R0"),
      TALUS_P(max_tff, false, 0, 1e5, true, "-", "the collapse is stopped (timeout) after this many tau_ff"),
      TALUS_P(hold_tff, false, 0, 1e5, false, "-",
              "measurement: > 0 runs the collapse exactly this many tau_ff whatever the stop rule (0: off)"),
      TALUS_P(max_overlap_ratio, false, 0, 1, true, "-", "stability guard: overlap beyond this R0 is a blow-up"),
      TALUS_P(energy_growth_tol, false, 0, 10, true, "-", "stability guard: energy growth beyond this m0 g H0 N"),
  };
#undef TALUS_P
  return table;
}

const ParamInfo* find_param(const std::string& name) {
  for (const auto& f : param_table())
    if (f.name == name) return &f;
  return nullptr;
}

namespace {
// Parameters that act only after settling: a settled column is shared across them.
const std::set<std::string>& post_settle_names() {
  static const std::set<std::string> s = {"bo",      "rc_ratio",          "rest_velocity",    "quiet_tff",
                                          "max_tff", "max_overlap_ratio", "energy_growth_tol", "hold_tff",
                                          "settle_window_tff", "stand_window_tff", "tol_eta", "tol_height",
                                          "tol_phi", "tol_fragments", "stable_fraction"};
  return s;
}
std::string format_value(const ParamInfo& f, double v) {
  char buf[64];
  if (f.integer)
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
  else
    std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::string settle_signature(const Params& p) {
  std::string s;
  for (const auto& f : param_table())
    if (!post_settle_names().count(f.name)) s += f.name + "=" + format_value(f, f.get(p)) + "\n";
  return s;
}

std::string canonical_text(const Params& p) {
  std::string s;
  for (const auto& f : param_table()) s += f.name + "=" + format_value(f, f.get(p)) + "\n";
  return s;
}

double eta0_paper(double a) { return a <= 3.0 ? 2.5 * a : 3.6 * std::pow(a, 0.7); }

}  // namespace talus
