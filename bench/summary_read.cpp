// bench/summary_read: what `talus summary` costs on a store of many runs, beside its peer, the same rows
// read from the run files' headers one by one (what a store without its /summary table would cost): the
// store's /summary is read once, whatever the number of runs. R synthetic runs (default 300, each with a
// 200-sample series and 2 000 deposit grains) are written to a scratch store, collated, then both reads are
// timed, best of 5.
//
//   cmake --build build --target summary_read
//   build/bench/summary_read [R [DIR, default /tmp/talus-summary-read]]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "study/campaign/campaign_file.hpp"
#include "study/common/atomic_file.hpp"
#include "study/store/seal.hpp"
#include "study/store/store.hpp"
#include "study/store/summary.hpp"
#include "run_records.hpp"

using namespace talus;

namespace {

RunRecord synthetic_run(uint64_t seed, std::size_t samples, std::size_t particles) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RunRecord r;
  r.engine.particles = static_cast<int64_t>(particles);
  r.engine.bo = double(seed % 50);
  r.engine.a = 1.0 + double(seed % 7);
  r.engine.seed = static_cast<int64_t>(seed);
  talus_test::name_as_done(r);
  RunResult& x = r.result;
  x.outcome = "at_rest";
  x.L0 = 10, x.H0 = 20, x.a = r.engine.a, x.tau_ff = 1.4, x.L_inf = 30 * u(rng), x.eta = u(rng), x.phi = u(rng);
  for (std::size_t i = 0; i < samples; ++i) {
    x.series.t.push_back(double(i)), x.series.front.push_back(u(rng)), x.series.eps.push_back(u(rng));
    x.series.kinetic.push_back(u(rng)), x.series.potential.push_back(u(rng)), x.series.elastic.push_back(u(rng));
    x.series.bond.push_back(u(rng)), x.series.dissipated.push_back(u(rng)), x.series.broken.push_back(u(rng));
    x.series.bonds_intact.push_back(int64_t(i)), x.series.fragments.push_back(int64_t(i));
    x.series.largest_fragment.push_back(int64_t(i)), x.series.height.push_back(u(rng)), x.series.phi.push_back(u(rng));
  }
  for (std::size_t i = 0; i < particles; ++i) {
    x.deposit.id.push_back(int32_t(i)), x.deposit.x.push_back(u(rng)), x.deposit.z.push_back(u(rng));
    x.deposit.radius.push_back(0.5), x.deposit.z0.push_back(u(rng));
  }
  return r;
}

template <class F>
double best_of(int reps, F&& f) {
  double best = 1e300;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 300;
  const std::string dir = argc > 2 ? argv[2] : "/tmp/talus-summary-read";
  std::filesystem::remove_all(dir);
  const StorePaths paths = StorePaths::of(dir + "/big.h5");
  paths.create_dirs();
  CampaignSpec c;
  c.name = "summary-read";
  c.text = "name: summary-read\n# synthetic\n";
  c.hash = xxh64_hex(c.text);
  for (int i = 0; i < runs; ++i) {
    const RunRecord r = synthetic_run(1000 + uint64_t(i), 200, 2000);
    write_run_file(paths.run_file(r.run_id), r);
    RunSpec s;
    s.engine = r.engine;
    s.analysis = r.analysis;
    s.id = r.run_id;
    c.runs.push_back(s);
  }
  regenerate_store(paths, c, compute_fits);
  std::size_t rows = 0, bytes = 0;
  const double store_s = best_of(5, [&] {
    const StoreSummary s = read_store_summary(paths.store);
    bytes = format_rows(s.rows, TableFormat::Table).size();
    rows = s.rows.size();
  });
  std::size_t headers = 0;
  const double files_s = best_of(5, [&] {
    std::vector<SummaryRow> from_files;
    for (const auto& name : list_files(paths.runs, ".h5")) {
      std::string why;
      if (auto r = try_read_run_file(paths.runs + "/" + name, false, &why)) from_files.push_back(summary_row(*r));
    }
    headers = from_files.size();
    bytes = format_rows(from_files, TableFormat::Table).size();
  });
  std::printf("summary of %d runs (%zu-byte table): from the store's /summary %.4f s (%zu rows); from the run files' "
              "headers %.4f s (%zu rows), %.1fx\n",
              runs, bytes, store_s, rows, files_s, headers, files_s / store_s);
  std::filesystem::remove_all(dir);
  return 0;
}
