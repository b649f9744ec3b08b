// The groups of the store's files, for store/*.cpp: a run's /runs/<run_id> (in a run file and, copied, in
// the store), the store's /summary and /fits, and the checks that make a run file a result. Every call
// under hdf5_mutex().
#pragma once
#include <H5Cpp.h>

#include <string>
#include <vector>

#include "study/store/run_file.hpp"
#include "study/store/summary_table.hpp"

namespace talus {

// /runs/<r.run_id> under `runs`, and the record back from such a group (with_data = false skips series/,
// deposit/ and grain/).
void write_run_group(H5::Group& runs, const RunRecord& r);
RunRecord read_run_group(const H5::Group& g, bool with_data);

// The root attributes that open a run file (format_version, kind, the build that wrote it); a reader
// trusts it once mark_run_file_complete() has put the last one.
void start_run_file(H5::H5File& f);
void mark_run_file_complete(H5::H5File& f);

// A run id: 16 lower-case hex digits.
bool is_run_id(const std::string& s);
// "" when the run's id is the one of the parameters it stores, else why it is not a result.
std::string id_problem(const RunRecord& r, const std::string& group, const std::string& path);

void write_summary(H5::Group& root, const std::vector<SummaryRow>& rows);
std::vector<SummaryRow> read_summary_group(const H5::Group& g);
void write_fits(H5::Group& root, const std::vector<FitRecord>& fits);
std::vector<FitRecord> read_fits(const H5::Group& g);

}  // namespace talus
