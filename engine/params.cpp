#include "params.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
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
      TALUS_P(tangential_law, true, 0, 1, false, "-",
              "spring: Cundall-Strack; paper: the paper's eqs. 2-3 read literally, F_t = min(k_t u_t, mu F_n) along "
              "the slip, u_t the slip's length (from bonding on; docs/physics.md)"),
      TALUS_P(release, true, 0, 1, false, "-",
              "at_bonding: bond and remove the wall in one step; after_rest: bond, let the column come to rest in "
              "its walls (the settling criterion), then remove the wall"),
      TALUS_P(friction_cap, true, 0, 1, false, "-",
              "contact: Coulomb cap mu max(f_n, 0); net: mu max(f_n - C, 0) for a bonded pair (the contact force "
              "minus the bond's pull)"),
      TALUS_P(tol_creep, false, 0, 1e6, true, "R0",
              "stop rule, standing: the median displacement of the column's 7 top-right corner grains over the "
              "stand window's second half must stay within this, under tangential_law paper (a creeping column is not standing)"),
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
                                          "tol_phi", "tol_fragments", "stable_fraction", "tangential_law",
                                          "release", "friction_cap", "tol_creep"};
  return s;
}
std::string format_value(const ParamInfo& f, double v) { return param_value_text(f.name, f.integer, v); }
// The line of f in a canonical text ("" for a parameter left out at its default).
std::string canonical_line(const ParamInfo& f, const Params& p) {
  static const Params defaults;
  const double v = f.get(p);
  if (omitted_at_default(f.name) && v == f.get(defaults)) return "";
  return f.name + "=" + format_value(f, v) + "\n";
}
}  // namespace

const std::vector<std::string>* param_choices(const std::string& name) {
  static const std::vector<std::string> law = {"spring", "paper"}, release = {"at_bonding", "after_rest"},
                                        cap = {"contact", "net"};
  if (name == "tangential_law") return &law;
  if (name == "release") return &release;
  if (name == "friction_cap") return &cap;
  return nullptr;
}

bool omitted_at_default(const std::string& name) {
  return name == "tangential_law" || name == "release" || name == "friction_cap" || name == "tol_creep";
}

std::string param_value_text(const std::string& name, bool integer, double v) {
  if (const auto* words = param_choices(name))
    if (v >= 0 && v < double(words->size()) && v == std::floor(v)) return (*words)[static_cast<std::size_t>(v)];
  char buf[64];
  if (integer)
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
  else
    std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool parse_param_value(const std::string& name, const std::string& text, double& v) {
  if (const auto* words = param_choices(name))
    for (std::size_t k = 0; k < words->size(); ++k)
      if ((*words)[k] == text) return v = double(k), true;
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

std::string settle_signature(const Params& p) {
  std::string s;
  for (const auto& f : param_table())
    if (!post_settle_names().count(f.name)) s += canonical_line(f, p);
  return s;
}

std::string canonical_text(const Params& p) {
  std::string s;
  for (const auto& f : param_table()) s += canonical_line(f, p);
  return s;
}

double eta0_paper(double a) { return a <= 3.0 ? 2.5 * a : 3.6 * std::pow(a, 0.7); }

}  // namespace talus
