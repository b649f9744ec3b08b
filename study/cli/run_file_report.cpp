#include "study/cli/run_file_report.hpp"

#include <cstdio>

#include "study/cli/exit_codes.hpp"
#include "study/cli/simulate.hpp"

namespace talus {

std::optional<RunRecord> run_file_at(const std::string& path, std::string* why) {
  if (!file_exists(path)) {
    if (why) *why = "no file " + path;
    return std::nullopt;
  }
  return try_read_run_file(path, false, why);
}

int status_of_run_file(const std::string& path, const RunRecord& r) {
  const RunResult& x = r.result;
  std::printf("run file %s: run %s (N = %lld, a = %g, Bo = %g, seed %lld): %s (%s%s)\n", path.c_str(),
              r.run_id.c_str(), (long long)r.engine.particles, r.engine.a, r.engine.bo, (long long)r.engine.seed,
              r.status.c_str(), x.outcome.c_str(), x.ended_by.empty() ? "" : (", ended by " + x.ended_by).c_str());
  std::printf("%llu settling and %llu collapse steps, %.1f s of wall time on %d thread(s), engine revision %d\n",
              (unsigned long long)x.settle_steps, (unsigned long long)x.steps, r.wall_s, r.threads,
              r.engine_revision);
  if (r.status == "failed") std::printf("failed: %s\n", x.failure.c_str());
  if (file_exists(simulate_checkpoint_path(path)))
    std::printf("checkpoint %s: a later run of talus simulate --out %s --force resumes from it\n",
                simulate_checkpoint_path(path).c_str(), path.c_str());
  return r.status == "failed" ? cli::kExitFailed : cli::kExitOk;  // as for a store: 1 when the run failed
}

int summary_of_run_file(const std::string& path, const RunRecord& r, TableFormat format) {
  const std::vector<SummaryRow> rows = {summary_row(r)};
  if (format != TableFormat::Csv)
    std::printf("%s run file %s, run %s\n\n", format == TableFormat::Markdown ? "##" : "run", path.c_str(),
                r.run_id.c_str());
  std::fputs(format_rows(rows, format).c_str(), stdout);
  return cli::kExitOk;
}

}  // namespace talus
