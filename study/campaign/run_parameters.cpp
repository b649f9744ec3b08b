#include "study/campaign/run_parameters.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

#include <xxhash.h>

#include "study/campaign/strict_yaml.hpp"

namespace talus {

namespace {

template <class S>
RunParam make_param(const ParamField<S>& f) {
  RunParam p;
  p.name = f.name;
  p.integer = f.integer;
  p.min = f.min;
  p.max = f.max;
  p.min_open = f.min_open;
  p.unit = f.unit;
  p.description = f.description;
  return p;
}

// Where a run of a column can run, narrower than what the engine's code accepts (its tests drop gravity
// to watch one collision; docs/stability.md, "Physical ranges"): name, min, max (both included). Past
// these a run never ends (dt or tau_ff -> 0 or inf) or has no column to speak of. The cost bound of
// study/campaign/run_limits.hpp then refuses the combinations that are still too long.
struct RunRange {
  const char* name;
  double min, max;
};
constexpr RunRange kRunRanges[] = {
    {"radius", 1e-6, 1e3},    // m: a micron grain to a boulder
    {"density", 1, 1e5},      // kg/m^3
    {"gravity", 1e-2, 1e3},   // m/s^2: a small moon's to 100 g; 0 has no free fall, so no column collapses
    {"kn", 1, 1e15},          // N/m
    {"dt_factor", 1e-4, 1},   // dt / tau_c: 100 times the paper's steps at most (its 0.01: docs/stability.md)
};

}  // namespace

std::string xxh64_hex(const std::string& text) {
  const XXH64_hash_t h = XXH64(text.data(), text.size(), 0);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, static_cast<uint64_t>(h));
  return buf;
}

double RunParam::get(const RunSpec& r) const {
  return analysis ? analysis_field->get(r.analysis) : engine_field->get(r.engine);
}

void RunParam::set(RunSpec& r, double v) const {
  if (analysis)
    analysis_field->set(r.analysis, v);
  else
    engine_field->set(r.engine, v);
}

std::string RunParam::check(double v) const {
  // A subnormal number keeps fewer digits than written (1e-320 reads as 9.99989e-321): not the value meant.
  if (v != 0 && std::fabs(v) < std::numeric_limits<double>::min())
    return yaml::format_number(v) + " is too close to 0 to be a double as written: write 0, or a value of "
           "magnitude at least 2.3e-308";
  return check_param_value(v, integer, min, max, min_open);
}

bool RunParam::choice_value(const std::string& word, double& v) const {
  if (!choices) return false;
  for (std::size_t k = 0; k < choices->size(); ++k)
    if ((*choices)[k] == word) return v = double(k), true;
  return false;
}

std::string RunParam::range_text() const {
  if (choices) {
    std::string s;
    for (std::size_t k = 0; k < choices->size(); ++k) s += (k ? (k + 1 == choices->size() ? " or " : ", ") : "") + (*choices)[k];
    return s;
  }
  const bool no_max = !std::isfinite(max) || max >= 1e300;
  const bool no_min = !std::isfinite(min) || min <= -1e300;
  std::string s = (min_open || no_min) ? "(" : "[";
  s += no_min ? "-inf" : yaml::format_number(min);
  s += ", ";
  s += no_max ? "inf)" : yaml::format_number(max) + "]";
  return s;
}

const std::vector<RunParam>& run_param_table() {
  static const std::vector<RunParam> table = [] {
    std::vector<RunParam> t;
    std::set<std::string> names;
    for (const auto& f : param_table()) {
      RunParam p = make_param(f);
      p.engine_field = &f;
      for (const RunRange& r : kRunRanges)
        if (p.name == r.name) p.min = r.min, p.max = r.max, p.min_open = false;
      p.choices = param_choices(f.name);
      t.push_back(p);
    }
    for (const auto& f : analysis_param_table()) {
      RunParam p = make_param(f);
      p.analysis = true;
      p.analysis_field = &f;
      p.choices = analysis_param_choices(f.name);
      t.push_back(p);
    }
    for (const auto& p : t)
      if (!names.insert(p.name).second)
        throw std::logic_error("parameter name '" + p.name +
                               "' appears twice in param_table() and analysis_param_table()");
    return t;
  }();
  return table;
}

const RunParam* find_run_param(const std::string& name) {
  for (const auto& p : run_param_table())
    if (p.name == name) return &p;
  return nullptr;
}

const RunParam* param_of_alias(const std::string& name) {
  // Names people write for a parameter (the paper's symbols, other codes' words). Only hints: a target
  // that is not in the tables is never suggested.
  static const std::vector<std::pair<std::string, std::string>> aliases = {
      {"n", "particles"},    {"N", "particles"}, {"num_particles", "particles"},
      {"mu", "friction"},    {"e", "restitution"}, {"dt", "dt_factor"},
      {"aspect_ratio", "a"}, {"aspect", "a"},    {"bond_number", "bo"},
      {"bond", "bo"},        {"k_n", "kn"},      {"stiffness", "kn"}};
  for (const auto& [alias, target] : aliases)
    if (alias == name) return find_run_param(target);
  return nullptr;
}

std::vector<std::string> run_param_names() {
  std::vector<std::string> names;
  for (const auto& p : run_param_table()) names.push_back(p.name);
  return names;
}

std::string RunParam::value_text(double v) const {
  if (choices && v >= 0 && v < double(choices->size()) && v == std::floor(v)) return (*choices)[static_cast<std::size_t>(v)];
  return param_value_text(name, integer, v);
}

std::string canonical_value(const RunParam& p, double v) {
  if (v == 0) v = 0.0;  // -0 and 0 are the same run
  return p.name + "=" + p.value_text(v);  // (a choice by its word)
}

std::string run_param_reference() {
  const RunSpec defaults;
  std::string s = "| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
  bool analysis = false;
  for (const auto& p : run_param_table()) {
    if (p.analysis && !analysis) {
      s += "| *analysis* | | | | | *the parameters of the measurements follow* |\n";
      analysis = true;
    }
    std::string desc = p.description;
    for (std::size_t i = 0; (i = desc.find('|', i)) != std::string::npos; i += 2) desc.replace(i, 1, "\\|");
    const std::string type = p.choices ? "choice" : p.integer ? "integer" : "real";
    const std::string def = p.choices ? p.value_text(p.get(defaults)) : yaml::format_number(p.get(defaults));
    s += "| `" + p.name + "` | " + type + " | " + def + " | " + p.range_text() + " | " +
         (p.unit.empty() || p.unit == "-" ? "" : p.unit) + " | " + desc + " |\n";
  }
  return s;
}

std::string RunSpec::canonical() const {
  static const RunSpec defaults;
  std::string s;
  for (const auto& p : run_param_table()) {
    const double v = p.get(*this);
    // An output parameter at its default (off), and an engine parameter added since (the model choices,
    // tol_creep) at its default, are left out: adding one kept every existing id.
    if (p.analysis && is_output_param(p.name) && v == p.get(defaults)) continue;
    if (!p.analysis && omitted_at_default(p.name) && v == p.get(defaults)) continue;
    s += canonical_value(p, v) + "\n";
  }
  return s;
}

std::string run_id(const RunSpec& r) { return xxh64_hex(r.canonical()); }

std::string settle_id(const Params& engine) { return xxh64_hex(settle_signature(engine)); }
std::string settle_id(const RunSpec& r) { return settle_id(r.engine); }

void assign_id(RunSpec& r) { r.id = run_id(r); }

}  // namespace talus
