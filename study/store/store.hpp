// The HDF5 results store (docs/store.md): one file per finished run under
// <store>.d/runs/, each written completely and moved into place atomically, and the one
// store file <store>.h5 regenerated from them (written to <store>.h5.tmp, renamed over it).
// The store holds the campaign text and hash, /runs/<run_id>/ for every finished run, the
// /summary table (one row per run) and /fits. h5py or h5dump read it without Talus.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "analysis/run_result.hpp"
#include "engine/params.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/run_status.hpp"
#include "study/store/store_paths.hpp"

namespace talus {

struct CampaignSpec;

// 2: strings are fixed-size, every dataset carries Fletcher32, the file is sealed (study/store/seal.hpp).
inline constexpr int kStoreFormatVersion = 2;
// Run files keep format 1: their layout reads as before (a sealed one too), for older talus as well.
// Within format 1, attributes were added that a reader finds or not (the written format_version stays 1):
//   1.0  the first run files
//   1.1  /runs/<id>@ended_by, the rule that ended the run ("" when absent)
//   1.2  /runs/<id>@engine_revision, and the engine_revision column of a store's /summary (absent: the run
//        was made by engine revision 1)
inline constexpr int kRunFileFormatVersion = 1;

struct StoreError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A file whose seal does not match its bytes (study/store/seal.hpp): flipped bits, a truncation.
struct DamagedFile : StoreError {
  using StoreError::StoreError;
};

// A whole, readable run file that is not a result: its run id is not that of the parameters it stores,
// or it is named after another run. Left where it is by the scans (not moved aside: it may be the run
// file of an earlier id scheme); its run is pending.
struct NotAResult : StoreError {
  using StoreError::StoreError;
};
// A run file without a seal (written before Talus sealed its files, or by another program, h5py say):
// not a result unless accept_unsealed_run_files(true) (`--accept-unsealed`), and then with a warning.
struct UnsealedFile : NotAResult {
  using NotAResult::NotAResult;
};
// --accept-unsealed: read unsealed run files (and restore runs from an unsealed store) as results;
// `warn` hears, once a file, which unsealed file was read (cli/ says it to the user).
void accept_unsealed_run_files(bool yes, std::function<void(const std::string&)> warn = {});
bool unsealed_run_files_accepted();

// The HDF5 library here is not built thread-safe: every HDF5 call of Talus holds this mutex.
std::recursive_mutex& hdf5_mutex();

// One phase of a run's wall time (study/run/run_profile.hpp; docs/store.md, "profile/").
struct PhaseTime {
  std::string phase;                        // setup, settle, release, collapse, tail, samples, ...
  double wall_s = 0, core_s = 0;            // wall seconds, and wall x threads
  double particle_steps = 0;                // mobile grains x steps (stepping phases only)
};

// One finished run: what /runs/<run_id>/ holds.
struct RunRecord {
  std::string run_id, settle_id;
  RunStatus status = RunStatus::failed;  // done | stable | failed
  double wall_s = 0;    // wall-clock seconds spent on the run (every start of it, settling included)
  int threads = 1;      // OpenMP threads of the run
  int engine_revision = kEngineRevision;  // the engine revision it ran under (1 for files without it)
  Params engine;
  AnalysisParams analysis;
  RunResult result;     // result.outcome, result.failure: the attributes `outcome`, `failure`
  std::vector<PhaseTime> profile;  // where wall_s went (empty in run files written before it)
};

// A failed run has no deposit, so its final numbers do not exist, and a number that does not exist is
// NaN (docs/store.md), never 0, which reads as eta = 0. A run that failed before its column settled has
// no settled height either (H0, a, tau_ff); L0, the walls' distance, is set when the column is built.
// What was measured up to the failure stays: the series, t_end, steps, energy_closure and the counts.
// (Run files of format 1 written before this rule hold 0 there: their rows read as NaN all the same.)
// One rule for a run's RunResult (run/run_job.cpp) and its /summary row (summary_row): the same names.
template <class FinalNumbers>
void blank_results_of_failed_run(FinalNumbers& r, bool settled) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  r.L_inf = r.H_inf = r.eta = r.phi = r.eps_inf = nan;
  if (!settled) r.H0 = r.a = r.tau_ff = nan;
}

// Writes one run file (root: format_version, kind = "run", complete = 1; /runs/<run_id>/)
// atomically: a reader sees either no file or the whole file.
void write_run_file(const std::string& path, const RunRecord& r);
// Reads a run file back; with_data = false skips series/, deposit/ and grain/.
// Throws StoreError when the file is missing, truncated, incomplete or of a newer format, when the
// run id it says is not the id of the parameters it stores, or when it is named as a run id
// (<16 hex digits>.h5) that is not its own (NotAResult); DamagedFile when its seal does not match;
// UnsealedFile when it has none (unless accept_unsealed_run_files).
RunRecord read_run_file(const std::string& path, bool with_data = true);
// As above, but returns nullopt (and the reason in *why, and in *not_a_result whether it is a
// NotAResult: such a file is left where it is, not moved aside) instead of throwing.
std::optional<RunRecord> try_read_run_file(const std::string& path, bool with_data, std::string* why,
                                           bool* not_a_result = nullptr);

// ---- the summary table ------------------------------------------------------------------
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

struct StoreSummary {
  std::string name, campaign_hash, campaign_text;
  int format_version = 0;
  std::vector<SummaryRow> rows;
  std::vector<FitRecord> fits;
};

// Reads the root attributes, /summary and /fits only (fast for any number of runs).
StoreSummary read_store_summary(const std::string& store_path);
// name and campaign_hash of an existing store, or nullopt if there is none / it is unreadable.
std::optional<std::pair<std::string, std::string>> read_store_identity(const std::string& store_path);

// What regenerate_store did.
struct CollateReport {
  int runs = 0;                        // run files copied
  int pending = 0;                     // campaign runs without a run file
  std::vector<std::string> skipped;    // unreadable run files, with the reason and where they were moved
  std::vector<std::string> outside;    // run ids of run files the campaign does not have (kept, left out)
};

// The runs of the store <paths.store> (campaign `name`'s) that have no run file in <store>.d/runs/ (a
// store copied without its folder, a lost run file): each is written back there as a sealed run file
// made of the store's copy (attribute restored_from; without snapshots, which a store does not hold),
// so that rebuilding the store loses no result. Only from a sealed store (an unsealed one with
// accept_unsealed_run_files), only runs whose id is that of their parameters. Returns their ids;
// *note says why nothing was restored when that is news. Call under the store's lock, before
// regenerate_store. (`talus collate --drop-missing-runs` skips it: the runs are then dropped.)
std::vector<std::string> restore_run_files(const StorePaths& paths, const std::string& name,
                                           std::string* note = nullptr);

// Rebuilds <store>.h5 from <store>.d/runs/*.h5 (rows in campaign order; run files of runs the
// campaign does not have are left out, and listed in the report), with /summary and /fits, made in memory, sealed and written atomically
// (NoSpace when the disk is full: the old store stays). A run file that does not read (damaged,
// incomplete, foreign) is moved aside to <run_id>.h5.corrupt and its run is pending: call it only
// under the store's lock.
// `fits` computes /fits from the rows (study/store/summary.cpp: compute_fits).
CollateReport regenerate_store(const StorePaths& paths, const CampaignSpec& campaign,
                               const std::function<std::vector<FitRecord>(const std::vector<SummaryRow>&)>& fits);

}  // namespace talus
