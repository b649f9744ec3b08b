// The /summary table of a store (one row per run, docs/store.md "/summary") and the records of /fits: the
// columns in their order, a run's row and a pending run's.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/params.hpp"
#include "study/store/run_file.hpp"
#include "study/store/run_status.hpp"

namespace talus {

struct SummaryRow {
  // the fixed leading columns of docs/store.md "/summary", in this order
  std::string run_id;
  RunStatus status = RunStatus::pending;
  double bo = 0, a_target = 0, a = 0;
  int64_t particles = 0, seed = 0;
  double L0 = 0, H0 = 0, L_inf = 0, H_inf = 0, eta = 0, phi = 0, eps_inf = 0;
  int64_t steps = 0;
  double wall_s = 0;
  // more
  std::string outcome, ended_by, settle_id;
  double tau_ff = 0, t_end = 0;
  int64_t fragments = 0, largest_fragment = 0, bonds_made = 0, bonds_broken = 0, lost = 0, threads = 0, engine_revision = 0;
  double energy_closure = 0;
  std::string failure;
};

// One column of /summary and of `talus summary`: the table that fixes their order.
struct SummaryColumn {
  enum Kind { Text, Int, Real } kind;
  std::string name, unit, description;
  std::function<std::string(const SummaryRow&)> text;
  std::function<int64_t(const SummaryRow&)> integer;
  std::function<double(const SummaryRow&)> real;
  std::function<void(SummaryRow&, const std::string&)> set_text;
  std::function<void(SummaryRow&, int64_t)> set_int;
  std::function<void(SummaryRow&, double)> set_real;
};
const std::vector<SummaryColumn>& summary_columns();

SummaryRow summary_row(const RunRecord& r);
// A row for a run of the campaign that has no run file yet: parameters set, numbers NaN.
SummaryRow pending_row(const std::string& run_id, const std::string& settle_id, const Params& p);

// One fit of /fits: a formula, its parameters (with uncertainties named "<p>_err") or a reason.
struct FitRecord {
  std::string name;                       // group name under /fits
  std::string formula;                    // e.g. "eta0 = c * a^p for a < 3"
  std::string status;                     // "ok", or why not ("not enough runs: 1 of 3 needed")
  int64_t runs = 0;                       // runs used
  std::vector<std::pair<std::string, double>> values;  // c, c_err, p, p_err, ...
};

}  // namespace talus
