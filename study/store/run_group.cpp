#include "study/store/store_groups.hpp"

#include "study/campaign/run_parameters.hpp"
#include "study/store/hdf5_io.hpp"
#include "study/store/snapshot_file.hpp"

namespace talus {

using namespace h5io;

namespace {

// ---- the fields of a run ------------------------------------------------------------------
struct RealSeries { const char* name; std::vector<double> TimeSeries::*m; const char* unit; const char* desc; };
struct IntSeries { const char* name; std::vector<int64_t> TimeSeries::*m; const char* unit; const char* desc; };
const RealSeries kRealSeries[] = {
    {"t", &TimeSeries::t, "s", "time since release (t = 0 when the right wall is removed)"},
    {"front", &TimeSeries::front, "m", "front x_f(t) of the main mass, from the left wall's inner face"},
    {"eps", &TimeSeries::eps, "1", "epsilon(t): volume of fine fragments (s = 1) / volume of all mobile particles"},
    {"kinetic", &TimeSeries::kinetic, "J", "kinetic energy (translation + rotation) of mobile particles"},
    {"potential", &TimeSeries::potential, "J", "potential energy m g z of mobile particles, z = 0 at the floor's top"},
    {"elastic", &TimeSeries::elastic, "J", "elastic energy of contacts (normal and tangential springs)"},
    {"bond", &TimeSeries::bond, "J", "potential energy C * gap of intact bonds"},
    {"dissipated", &TimeSeries::dissipated, "J", "energy dissipated by dashpots and Coulomb sliding since release"},
    {"broken", &TimeSeries::broken, "J", "bond potential released by broken bonds since release"},
    {"height", &TimeSeries::height, "m", "H(t): largest z + R over mobile particles, above the floor's top"},
    {"phi", &TimeSeries::phi, "1", "Phi(t) of the particles displaced so far (NaN while none is)"},
    {"displaced", &TimeSeries::displaced, "1", "volume fraction of mobile particles displaced > displaced_ratio R0"},
};
const IntSeries kIntSeries[] = {
    {"bonds_intact", &TimeSeries::bonds_intact, "1", "number of intact bonds"},
    {"fragments", &TimeSeries::fragments, "1", "number of bond-connected fragments (singletons included)"},
    {"largest_fragment", &TimeSeries::largest_fragment, "1", "particles in the largest fragment"},
};

struct RealScalar { const char* name; double RunResult::*m; };
struct IntScalar { const char* name; int64_t RunResult::*m; };
struct UIntScalar { const char* name; uint64_t RunResult::*m; };
const RealScalar kRealScalars[] = {
    {"L0", &RunResult::L0}, {"H0", &RunResult::H0}, {"a", &RunResult::a}, {"tau_ff", &RunResult::tau_ff},
    {"L_inf", &RunResult::L_inf}, {"H_inf", &RunResult::H_inf}, {"eta", &RunResult::eta},
    {"phi", &RunResult::phi}, {"eps_inf", &RunResult::eps_inf}, {"t_end", &RunResult::t_end},
    {"energy_initial", &RunResult::energy_initial}, {"energy_closure", &RunResult::energy_closure},
};
const IntScalar kIntScalars[] = {
    {"fragments", &RunResult::fragments}, {"largest_fragment", &RunResult::largest_fragment},
    {"bonds_made", &RunResult::bonds_made}, {"bonds_broken", &RunResult::bonds_broken}, {"lost", &RunResult::lost},
};
const UIntScalar kUIntScalars[] = {{"steps", &RunResult::steps}, {"settle_steps", &RunResult::settle_steps}};

}  // namespace

void write_run_group(H5::Group& runs, const RunRecord& r) {
  H5::Group g = runs.createGroup(r.run_id);
  put_str(g, "status", status_word(r.status));
  put_str(g, "outcome", r.result.outcome);
  put_str(g, "failure", r.result.failure);
  put_str(g, "ended_by", r.result.ended_by);
  if (!r.result.rule_log.empty()) put_str(g, "rule_log", r.result.rule_log);
  put_f64(g, "wall_s", r.wall_s);
  put_i64(g, "threads", r.threads);
  put_i64(g, "engine_revision", r.engine_revision);
  put_str(g, "run_id", r.run_id);
  put_str(g, "settle_id", r.settle_id);
  put_provenance(g);  // copied into the store with the group: each run says what build ran it

  H5::Group params = g.createGroup("params");
  for (const auto& f : param_table()) {
    if (f.integer) put_i64(params, f.name, static_cast<int64_t>(f.get(r.engine)));
    else put_f64(params, f.name, f.get(r.engine));
  }
  for (const auto& f : analysis_param_table()) {
    if (f.integer) put_i64(params, f.name, static_cast<int64_t>(f.get(r.analysis)));
    else put_f64(params, f.name, f.get(r.analysis));
  }

  H5::Group scalars = g.createGroup("scalars");
  for (const auto& s : kRealScalars) put_f64(scalars, s.name, r.result.*s.m);
  for (const auto& s : kIntScalars) put_i64(scalars, s.name, r.result.*s.m);
  for (const auto& s : kUIntScalars) put_u64(scalars, s.name, r.result.*s.m);

  H5::Group series = g.createGroup("series");
  for (const auto& s : kRealSeries)
    put_vec(series, s.name, r.result.series.*s.m, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, s.unit, s.desc);
  for (const auto& s : kIntSeries)
    put_vec(series, s.name, r.result.series.*s.m, PredType::STD_I64LE, PredType::NATIVE_INT64, s.unit, s.desc);

  const Deposit& d = r.result.deposit;
  H5::Group dep = g.createGroup("deposit");
  const auto I32 = PredType::STD_I32LE, NI32 = PredType::NATIVE_INT32;
  const auto F64 = PredType::IEEE_F64LE, NF64 = PredType::NATIVE_DOUBLE;
  const auto U8 = PredType::STD_U8LE, NU8 = PredType::NATIVE_UINT8;
  put_vec(dep, "id", d.id, I32, NI32, "1", "permanent particle id (0..N-1), rows ordered by id");
  put_vec(dep, "x", d.x, F64, NF64, "m", "final x of the particle centre, from the left wall's inner face");
  put_vec(dep, "z", d.z, F64, NF64, "m", "final height of the particle centre above the floor's top");
  put_vec(dep, "radius", d.radius, F64, NF64, "m", "particle radius");
  put_vec(dep, "z0", d.z0, F64, NF64, "m", "height at release (stratigraphy)");
  put_vec(dep, "fragment", d.fragment, I32, NI32, "1", "label of the particle's fragment (0..n_fragments-1)");
  put_vec(dep, "fragment_size", d.fragment_size, I32, NI32, "1", "particles in the particle's fragment");
  put_vec(dep, "displaced", d.displaced, U8, NU8, "bool",
          "1 if the particle moved more than displaced_ratio * R0 since release");
  put_vec(dep, "main_mass", d.main_mass, U8, NU8, "bool", "1 if the particle belongs to the main (largest contact) cluster");

  write_cracks(g, r.result.cracks);  // when recorded (crack_dt_tff > 0)

  if (!r.profile.empty()) {  // where the wall time went (study/run/run_profile.hpp)
    H5::Group prof = g.createGroup("profile");
    std::vector<std::string> phase;
    std::vector<double> wall, core, steps;
    for (const auto& p : r.profile)
      phase.push_back(p.phase), wall.push_back(p.wall_s), core.push_back(p.core_s), steps.push_back(p.particle_steps);
    put_strings(prof, "phase", phase, "1", "phase of the run (docs/store.md, profile/)");
    put_vec(prof, "wall_s", wall, F64, NF64, "s", "wall-clock seconds of the phase, summed over every start of the run");
    put_vec(prof, "core_s", core, F64, NF64, "s", "core-seconds of the phase: wall seconds x the run's threads");
    put_vec(prof, "particle_steps", steps, F64, NF64, "1", "mobile grains x steps done in the phase");
  }

  H5::Group grain = g.createGroup("grain");
  put_vec(grain, "s", r.result.grain.s, F64, NF64, "1", "fragment sizes present among displaced particles, ascending");
  put_vec(grain, "F", r.result.grain.F, F64, NF64, "1",
          "volume fraction of displaced particles whose fragment size is <= s");
}

RunRecord read_run_group(const H5::Group& g, bool with_data) {
  RunRecord r;
  const std::string status = get_str(g, "status");
  const std::optional<RunStatus> st = status_of_word(status);
  if (!st || (!is_result(*st) && *st != RunStatus::failed))
    throw StoreError("run status '" + status + "' is none of done, stable, failed");
  r.status = *st;
  r.result.outcome = get_str(g, "outcome");
  r.result.failure = get_str(g, "failure");
  if (g.attrExists("ended_by")) r.result.ended_by = get_str(g, "ended_by");  // (from format 1.1)
  if (g.attrExists("rule_log")) r.result.rule_log = get_str(g, "rule_log");
  r.wall_s = get_f64(g, "wall_s");
  r.threads = static_cast<int>(get_i64(g, "threads"));
  // absent from files of format 1.0 and 1.1 (store.hpp): those runs were made by revision 1
  r.engine_revision = g.attrExists("engine_revision") ? static_cast<int>(get_i64(g, "engine_revision")) : 1;
  r.run_id = get_str(g, "run_id");
  r.settle_id = get_str(g, "settle_id");

  H5::Group params = g.openGroup("params");
  for (const auto& f : param_table())
    if (params.attrExists(f.name)) f.set(r.engine, get_f64(params, f.name));
  for (const auto& f : analysis_param_table())
    if (params.attrExists(f.name)) f.set(r.analysis, get_f64(params, f.name));

  H5::Group scalars = g.openGroup("scalars");
  for (const auto& s : kRealScalars) r.result.*s.m = get_f64(scalars, s.name);
  for (const auto& s : kIntScalars) r.result.*s.m = get_i64(scalars, s.name);
  for (const auto& s : kUIntScalars) r.result.*s.m = get_u64(scalars, s.name);
  if (g.nameExists("profile")) {  // absent from run files written before it
    H5::Group prof = g.openGroup("profile");
    const auto phase = get_strings(prof, "phase");
    const auto wall = get_vec<double>(prof, "wall_s", PredType::NATIVE_DOUBLE);
    const auto core = get_vec<double>(prof, "core_s", PredType::NATIVE_DOUBLE);
    const auto steps = get_vec<double>(prof, "particle_steps", PredType::NATIVE_DOUBLE);
    if (wall.size() != phase.size() || core.size() != phase.size() || steps.size() != phase.size())
      throw StoreError("profile/ datasets of unequal lengths");
    for (std::size_t i = 0; i < phase.size(); ++i) r.profile.push_back({phase[i], wall[i], core[i], steps[i]});
  }
  if (!with_data) return r;

  H5::Group series = g.openGroup("series");
  for (const auto& s : kRealSeries)  // (height, phi, displaced: absent from files of engine revision <= 4)
    if (series.nameExists(s.name)) r.result.series.*s.m = get_vec<double>(series, s.name, PredType::NATIVE_DOUBLE);
  for (const auto& s : kIntSeries) r.result.series.*s.m = get_vec<int64_t>(series, s.name, PredType::NATIVE_INT64);
  Deposit& d = r.result.deposit;
  H5::Group dep = g.openGroup("deposit");
  d.id = get_vec<int32_t>(dep, "id", PredType::NATIVE_INT32);
  d.x = get_vec<double>(dep, "x", PredType::NATIVE_DOUBLE);
  d.z = get_vec<double>(dep, "z", PredType::NATIVE_DOUBLE);
  d.radius = get_vec<double>(dep, "radius", PredType::NATIVE_DOUBLE);
  d.z0 = get_vec<double>(dep, "z0", PredType::NATIVE_DOUBLE);
  d.fragment = get_vec<int32_t>(dep, "fragment", PredType::NATIVE_INT32);
  d.fragment_size = get_vec<int32_t>(dep, "fragment_size", PredType::NATIVE_INT32);
  d.displaced = get_vec<uint8_t>(dep, "displaced", PredType::NATIVE_UINT8);
  d.main_mass = get_vec<uint8_t>(dep, "main_mass", PredType::NATIVE_UINT8);
  H5::Group grain = g.openGroup("grain");
  r.result.grain.s = get_vec<double>(grain, "s", PredType::NATIVE_DOUBLE);
  r.result.grain.F = get_vec<double>(grain, "F", PredType::NATIVE_DOUBLE);
  r.result.cracks = read_cracks(g);
  return r;
}

}  // namespace talus
