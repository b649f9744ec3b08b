#include "study/store/summary_table.hpp"

#include <limits>

#include "study/store/hdf5_io.hpp"
#include "study/store/store_groups.hpp"

namespace talus {

using namespace h5io;

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// ---- summary ------------------------------------------------------------------------------
const std::vector<SummaryColumn>& summary_columns() {
  using C = SummaryColumn;
#define TXT(field, unit, desc)                                                                          \
  C{C::Text, #field, unit, desc, [](const SummaryRow& r) { return r.field; }, nullptr, nullptr,          \
    [](SummaryRow& r, const std::string& v) { r.field = v; }, nullptr, nullptr}
#define INT(field, unit, desc)                                                                          \
  C{C::Int, #field, unit, desc, nullptr, [](const SummaryRow& r) { return static_cast<int64_t>(r.field); }, \
    nullptr, nullptr, [](SummaryRow& r, int64_t v) { r.field = v; }, nullptr}
#define REAL(field, unit, desc)                                                                         \
  C{C::Real, #field, unit, desc, nullptr, nullptr, [](const SummaryRow& r) { return r.field; }, nullptr,  \
    nullptr, [](SummaryRow& r, double v) { r.field = v; }}
  static const std::vector<SummaryColumn> cols = {
      TXT(run_id, "", "run id: 16 hex digits of xxh64 of the canonical resolved parameters"),
      C{C::Text, "status", "", "done | stable (the column never failed) | failed | pending",
        [](const SummaryRow& r) { return std::string(status_word(r.status)); }, nullptr, nullptr,
        [](SummaryRow& r, const std::string& v) { r.status = status_of_word(v).value_or(RunStatus::failed); },
        nullptr, nullptr},
      REAL(bo, "1", "Bond number Bo = C / (m0 g)"),
      REAL(a_target, "1", "target aspect ratio (parameter a)"),
      REAL(a, "1", "measured aspect ratio H0 / L0 of the settled column"),
      INT(particles, "1", "N, mobile particles"),
      INT(seed, "1", "seed of the radius stream"),
      REAL(L0, "m", "inner width between the walls"),
      REAL(H0, "m", "settled height above the floor"),
      REAL(L_inf, "m", "final runout: front of the main mass from the left wall's inner face"),
      REAL(H_inf, "m", "final height of the deposit"),
      REAL(eta, "1", "normalised runout (L_inf - L0) / L0"),
      REAL(phi, "1", "degree of fragmentation Phi = A / A0"),
      REAL(eps_inf, "1", "final volume fraction of fine fragments"),
      INT(steps, "1", "collapse steps"),
      REAL(wall_s, "s", "wall-clock time of the run"),
      TXT(outcome, "", "engine outcome: at_rest, stable, max_time, unstable, lost_particles, settle_failed, ..."),
      TXT(ended_by, "", "rule that ended the collapse (docs/stop_rule.md): rest | settled | standing | hold; empty "
                        "when failed (older runs: standing_on_average too)"),
      TXT(settle_id, "", "id of the settled column (shared by runs that differ only after settling)"),
      REAL(tau_ff, "s", "free-fall time sqrt(H0 / 2g)"),
      REAL(t_end, "s", "simulated time at the end of the collapse"),
      INT(fragments, "1", "final number of fragments"),
      INT(largest_fragment, "1", "particles in the largest final fragment"),
      INT(bonds_made, "1", "bonds made at release"),
      INT(bonds_broken, "1", "bonds broken during the collapse"),
      INT(lost, "1", "particles lost off the floor's end"),
      INT(threads, "1", "threads of the run"),
      INT(engine_revision, "1", "engine revision the run ran under (docs/store.md; 1 = before the release spring fix)"),
      REAL(energy_closure, "1", "max relative error of the energy budget over the run"),
      TXT(failure, "", "cause and fix, when failed"),
  };
#undef TXT
#undef INT
#undef REAL
  return cols;
}

SummaryRow summary_row(const RunRecord& r) {
  SummaryRow s;
  const RunResult& x = r.result;
  s.run_id = r.run_id;
  s.status = r.status;
  s.bo = r.engine.bo;
  s.a_target = r.engine.a;
  s.a = x.a;
  s.particles = r.engine.particles;
  s.seed = r.engine.seed;
  s.L0 = x.L0;
  s.H0 = x.H0;
  s.L_inf = x.L_inf;
  s.H_inf = x.H_inf;
  s.eta = x.eta;
  s.phi = x.phi;
  s.eps_inf = x.eps_inf;
  s.steps = static_cast<int64_t>(x.steps);
  s.wall_s = r.wall_s;
  s.outcome = x.outcome;
  s.ended_by = x.ended_by;
  s.settle_id = r.settle_id;
  s.tau_ff = x.tau_ff;
  s.t_end = x.t_end;
  s.fragments = x.fragments;
  s.largest_fragment = x.largest_fragment;
  s.bonds_made = x.bonds_made;
  s.bonds_broken = x.bonds_broken;
  s.lost = x.lost;
  s.threads = r.threads;
  s.engine_revision = r.engine_revision;
  s.energy_closure = x.energy_closure;
  s.failure = x.failure;
  if (r.status == RunStatus::failed) blank_results_of_failed_run(s, s.a > 0);  // (also of files that hold 0 there)
  return s;
}

SummaryRow pending_row(const std::string& run_id, const std::string& settle_id, const Params& p) {
  SummaryRow s;
  s.run_id = run_id;
  s.status = RunStatus::pending;
  s.settle_id = settle_id;
  s.bo = p.bo;
  s.a_target = p.a;
  s.particles = p.particles;
  s.seed = p.seed;
  s.a = s.L0 = s.H0 = s.L_inf = s.H_inf = s.eta = s.phi = s.eps_inf = s.wall_s = kNaN;
  s.tau_ff = s.t_end = s.energy_closure = kNaN;
  return s;
}

void write_summary(H5::Group& root, const std::vector<SummaryRow>& rows) {
  H5::Group g = root.createGroup("summary");
  std::string order;
  for (const auto& c : summary_columns()) {
    order += (order.empty() ? "" : ",") + c.name;
    switch (c.kind) {
      case SummaryColumn::Text: {
        std::vector<std::string> v;
        for (const auto& r : rows) v.push_back(c.text(r));
        put_strings(g, c.name, v, c.unit, c.description);
        break;
      }
      case SummaryColumn::Int: {
        std::vector<int64_t> v;
        for (const auto& r : rows) v.push_back(c.integer(r));
        put_vec(g, c.name, v, PredType::STD_I64LE, PredType::NATIVE_INT64, c.unit, c.description);
        break;
      }
      case SummaryColumn::Real: {
        std::vector<double> v;
        for (const auto& r : rows) v.push_back(c.real(r));
        put_vec(g, c.name, v, PredType::IEEE_F64LE, PredType::NATIVE_DOUBLE, c.unit, c.description);
        break;
      }
    }
  }
  put_str(g, "columns", order);
  put_i64(g, "rows", static_cast<int64_t>(rows.size()));
}

std::vector<SummaryRow> read_summary_group(const H5::Group& g) {
  int64_t n = get_i64(g, "rows");
  std::vector<SummaryRow> rows(static_cast<std::size_t>(n));
  for (const auto& c : summary_columns()) {
    if (!g.nameExists(c.name)) continue;
    auto check = [&](std::size_t m) {
      if (m != rows.size()) throw StoreError("/summary/" + c.name + " has " + std::to_string(m) + " rows, not " +
                                             std::to_string(rows.size()));
    };
    switch (c.kind) {
      case SummaryColumn::Text: {
        auto v = get_strings(g, c.name);
        check(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) c.set_text(rows[i], v[i]);
        break;
      }
      case SummaryColumn::Int: {
        auto v = get_vec<int64_t>(g, c.name, PredType::NATIVE_INT64);
        check(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) c.set_int(rows[i], v[i]);
        break;
      }
      case SummaryColumn::Real: {
        auto v = get_vec<double>(g, c.name, PredType::NATIVE_DOUBLE);
        check(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) c.set_real(rows[i], v[i]);
        break;
      }
    }
  }
  if (!g.nameExists("engine_revision"))  // a /summary of format 1.0 or 1.1 runs: they were revision 1
    for (SummaryRow& r : rows)
      if (r.status != RunStatus::pending) r.engine_revision = 1;
  return rows;
}

void write_fits(H5::Group& root, const std::vector<FitRecord>& fits) {
  H5::Group g = root.createGroup("fits");
  for (const auto& f : fits) {
    H5::Group fg = g.createGroup(f.name);
    put_str(fg, "formula", f.formula);
    put_str(fg, "status", f.status);
    put_i64(fg, "runs", f.runs);
    std::string names;
    for (const auto& [k, v] : f.values) {
      put_f64(fg, k, v);
      names += (names.empty() ? "" : ",") + k;
    }
    put_str(fg, "parameters", names);
  }
}

std::vector<FitRecord> read_fits(const H5::Group& g) {
  std::vector<FitRecord> out;
  for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
    FitRecord f;
    f.name = g.getObjnameByIdx(i);
    H5::Group fg = g.openGroup(f.name);
    f.formula = get_str(fg, "formula");
    f.status = get_str(fg, "status");
    f.runs = get_i64(fg, "runs");
    std::string names = get_str(fg, "parameters");
    std::size_t pos = 0;
    while (!names.empty() && pos <= names.size()) {
      std::size_t comma = names.find(',', pos);
      std::string k = names.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      f.values.emplace_back(k, get_f64(fg, k));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace talus
