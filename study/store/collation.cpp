#include "study/store/collation.hpp"

#include <map>
#include <set>

#include "study/campaign/campaign_file.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/hdf5_io.hpp"
#include "study/store/store.hpp"
#include "study/store/store_groups.hpp"

namespace talus {

using namespace h5io;

namespace {

// The run files of a store that read whole, by run id: their rows and their files. The others go into the
// report's skipped list, moved aside (an unsealed one is left where it is).
struct ReadRuns {
  std::map<std::string, SummaryRow> row_of;
  std::map<std::string, std::string> file_of;
};

void set_aside_into(CollateReport& report, const std::string& path, const std::string& why) {
  const std::string aside = set_aside(path);
  report.skipped.push_back(why + (aside.empty() ? "" : "; moved to " + aside));
}

ReadRuns read_run_files(const StorePaths& paths, CollateReport& report) {
  ReadRuns runs;
  for (const auto& name : list_files(paths.runs, ".h5")) {
    std::string path = paths.runs + "/" + name, why;
    bool unsealed = false;
    auto rec = try_read_run_file(path, false, &why, &unsealed);
    if (!rec && unsealed) {  // not a result, but left where it is (--accept-unsealed reads an unsealed one)
      report.skipped.push_back(why);
      continue;
    }
    if (!rec) {
      set_aside_into(report, path, why);
      continue;
    }
    runs.file_of[rec->run_id] = path;
    runs.row_of[rec->run_id] = summary_row(*rec);
  }
  return runs;
}

// Every run of the campaign in order. A run file of a run the campaign does not have (an earlier text's,
// docs/store.md "A campaign that changed") stays on disk but out of the store: not in /runs, /summary or
// the fits; it is listed in the report.
std::vector<std::string> campaign_order(const CampaignSpec& campaign, const ReadRuns& runs, CollateReport& report) {
  std::vector<std::string> order;
  std::set<std::string> seen;
  for (const auto& run : campaign.runs)
    if (seen.insert(run.id).second) order.push_back(run.id);
  for (const auto& [id, row] : runs.row_of)
    if (!seen.count(id)) report.outside.push_back(id);
  return order;
}

// /runs/<id> of every run in `order` that has a run file, copied from it; a file whose data do not copy
// is moved aside and its run left pending (under the HDF5 lock).
void copy_run_groups(H5::H5File& out, const std::vector<std::string>& order, ReadRuns& runs, CollateReport& report) {
  H5::Group group = out.createGroup("runs");
  for (const auto& id : order) {
    auto f = runs.file_of.find(id);
    if (f == runs.file_of.end()) continue;
    bool copied = false;
    try {
      H5::H5File src(f->second, H5F_ACC_RDONLY);
      const std::string from = "runs/" + id;
      copied = H5Ocopy(src.getId(), from.c_str(), group.getId(), id.c_str(), H5P_DEFAULT, H5P_DEFAULT) >= 0;
    } catch (const H5::Exception&) {
    }
    if (!copied) {  // a file written before the seal, damaged past what was read of it
      if (H5Lexists(group.getId(), id.c_str(), H5P_DEFAULT) > 0) H5Ldelete(group.getId(), id.c_str(), H5P_DEFAULT);
      set_aside_into(report, f->second, f->second + ": damaged run file: its data do not read");
      runs.row_of.erase(id);
      continue;
    }
    ++report.runs;
    kill_point("store_copy");
  }
}

// The rows of /summary in campaign order: a run's row, or a pending row for a run without a run file.
std::vector<SummaryRow> summary_rows(const CampaignSpec& campaign, const std::vector<std::string>& order,
                                     const ReadRuns& runs, CollateReport& report) {
  std::vector<SummaryRow> rows;
  std::map<std::string, const RunSpec*> spec_of;
  for (const auto& run : campaign.runs) spec_of.emplace(run.id, &run);
  for (const auto& id : order) {
    auto it = runs.row_of.find(id);
    if (it != runs.row_of.end()) {
      rows.push_back(it->second);
    } else if (auto sp = spec_of.find(id); sp != spec_of.end()) {
      rows.push_back(pending_row(id, settle_id(*sp->second), sp->second->engine));
      ++report.pending;
    }
  }
  return rows;
}

}  // namespace

CollateReport regenerate_store(const StorePaths& paths, const CampaignSpec& campaign,
                               const std::function<std::vector<FitRecord>(const std::vector<SummaryRow>&)>& fits) {
  CollateReport report;
  std::string image;
  {
    std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
    H5::Exception::dontPrint();
    ReadRuns runs = read_run_files(paths, report);
    const std::vector<std::string> order = campaign_order(campaign, runs, report);
    try {
      MemoryFile m(temp_path_for(paths.store), 1 << 20);
      H5::H5File& out = m.file();
      put_str(out, "name", campaign.name);
      put_str(out, "campaign_hash", campaign.hash);
      put_i64(out, "format_version", kStoreFormatVersion);
      put_str(out, "kind", "store");
      put_provenance(out);
      put_text(out, "campaign_text", campaign.text);
      copy_run_groups(out, order, runs, report);
      const std::vector<SummaryRow> rows = summary_rows(campaign, order, runs, report);
      write_summary(out, rows);
      write_fits(out, fits(rows));
      image = m.sealed_image();
    } catch (const H5::Exception& e) {
      throw StoreError("cannot write store " + paths.store + ": " + h5_message(e));
    }
  }
  write_file_atomic(paths.store, image);
  return report;
}

}  // namespace talus
