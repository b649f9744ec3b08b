// A run file (docs/store.md): one finished run, /runs/<run_id>/, written whole and moved into place
// atomically, sealed; read back with its seal and its run id checked.
#pragma once
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis_params.hpp"
#include "analysis/run_result.hpp"
#include "engine/params.hpp"
#include "study/store/hdf5_lock.hpp"
#include "study/store/run_status.hpp"
#include "study/store/store_errors.hpp"

namespace talus {

// Run files keep format 1: their layout reads as before (a sealed one too), for older talus as well.
// Within format 1, attributes were added that a reader finds or not (the written format_version stays 1):
//   1.0  the first run files
//   1.1  /runs/<id>@ended_by, the rule that ended the run ("" when absent)
//   1.2  /runs/<id>@engine_revision, and the engine_revision column of a store's /summary (absent: the run
//        was made by engine revision 1)
inline constexpr int kRunFileFormatVersion = 1;

// --accept-unsealed: read unsealed run files (and restore runs from an unsealed store) as results;
// `warn` hears, once a file, which unsealed file was read (cli/ says it to the user).
void accept_unsealed_run_files(bool yes, std::function<void(const std::string&)> warn = {});
bool unsealed_run_files_accepted();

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

}  // namespace talus
