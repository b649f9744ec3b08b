// Collation: the store file <store>.h5 rebuilt from the run files of <store>.d/runs/, and the run files
// written back from a store that lost them.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "study/store/store_paths.hpp"
#include "study/store/summary_table.hpp"

namespace talus {

struct CampaignSpec;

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
