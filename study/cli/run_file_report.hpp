// `talus status FILE` and `talus summary FILE` where FILE is one run file (talus simulate's --out, or a
// store's <store>.d/runs/<run_id>.h5) rather than a store: the same report for its one run.
#pragma once
#include <optional>
#include <string>

#include "study/store/store.hpp"
#include "study/store/summary.hpp"

namespace talus {

// The run of `path` when it is a complete run file (its header only), else nullopt and why in *why.
std::optional<RunRecord> run_file_at(const std::string& path, std::string* why);

int status_of_run_file(const std::string& path, const RunRecord& r);
int summary_of_run_file(const std::string& path, const RunRecord& r, TableFormat format);

}  // namespace talus
