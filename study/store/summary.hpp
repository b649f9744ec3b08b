// The per-run table and the fits of a store, as `talus summary` prints them, and /fits.
#pragma once
#include <string>
#include <vector>

#include "study/store/store.hpp"

namespace talus {

enum class TableFormat { Table, Csv, Markdown };

// The runs the fits take (docs/store.md, "/fits"): the columns that collapsed, status done. A stable column
// never failed (its runout is no runout of a collapse) and a failed run is no result. The Python fits
// take the same runs (python/talus/fits.py, collapsed()).
bool fitted(const SummaryRow& r);

// /fits from the summary rows (analysis/fits.hpp): eta0(a) as two power laws split at a = 3 on the
// Bo = 0 runs, and eta/eta0 = alpha + beta Phi^gamma on every fitted run whose eta0 is known
// (the mean eta of the Bo = 0 runs with the same N and target a). A fit that lacks runs says so.
std::vector<FitRecord> compute_fits(const std::vector<SummaryRow>& rows);

// The table: csv has every column of summary_columns() (the fixed leading columns of docs/store.md
// "/summary" first) with reals at %.17g (exact round trip) and NaN as an empty field; table and
// markdown show the fixed leading columns and the outcome, then the failures with their reasons.
std::string format_rows(const std::vector<SummaryRow>& rows, TableFormat format);
std::string format_fits(const std::vector<FitRecord>& fits, TableFormat format);

}  // namespace talus
