// `talus summary STORE [--format table|csv|markdown]`: the per-run table and the fits of a store, or one run
// file's row.
#pragma once
#include <string>

namespace talus {

int cmd_summary(const std::string& store, const std::string& format_name);

}  // namespace talus
