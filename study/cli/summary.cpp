#include "study/cli/summary.hpp"

#include <cstdio>

#include "study/cli/exit_codes.hpp"
#include "study/cli/store_argument.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/lock.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"

namespace talus {

using namespace cli;

int summary_of_run_file(const std::string& path, const RunRecord& r, TableFormat format) {
  const std::vector<SummaryRow> rows = {summary_row(r)};
  if (format != TableFormat::Csv)
    std::printf("%s run file %s, run %s\n\n", format == TableFormat::Markdown ? "##" : "run", path.c_str(),
                r.run_id.c_str());
  std::fputs(format_rows(rows, format).c_str(), stdout);
  return cli::kExitOk;
}

int cmd_summary(const std::string& store, const std::string& format_name) {
  TableFormat format = format_name == "csv" ? TableFormat::Csv
                       : format_name == "markdown" ? TableFormat::Markdown
                                                   : TableFormat::Table;
  if (auto run = run_file_at(store, nullptr)) return summary_of_run_file(store, *run, format);  // one run file
  const StorePaths paths = StorePaths::of(store);
  StoreSummary s;
  try {
    s = read_store_summary(paths.store);
  } catch (const DamagedFile& e) {
    error(std::string(e.what()) + "; " +
          (list_files(paths.runs, ".h5").empty()
               ? "it has no run files (" + paths.runs + ") to rebuild it from: restore it from a copy"
               : "rebuild it from its run files with `talus collate " + paths.store + "`"));
    return kExitInput;
  } catch (const StoreError& e) {
    error(e.what());
    return kExitInput;
  }
  if (lock_is_held(paths.lock, paths.dir))
    for (auto& r : s.rows)
      if (r.status == RunStatus::pending && file_exists(paths.checkpoint(r.run_id))) r.status = RunStatus::running;
  if (format != TableFormat::Csv)
    std::printf("%s campaign '%s' (%s), %zu runs\n\n", format == TableFormat::Markdown ? "##" : "store",
                s.name.c_str(), s.campaign_hash.c_str(), s.rows.size());
  std::fputs(format_rows(s.rows, format).c_str(), stdout);
  // csv stays machine-readable on stdout: the fits go to stderr.
  std::fputs(format_fits(s.fits, format).c_str(), format == TableFormat::Csv ? stderr : stdout);
  return kExitOk;
}

}  // namespace talus
