// The settled-column cache (study/run/settled_column.hpp) is one format for the store and `talus bench`: a
// state file of kind "settled" named <dir>/<settle_id>.bin; a column read back steps through the same bits
// as the one kept; a damaged or foreign file is said and removed, never loaded.
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/run/bench_column.hpp"
#include "study/common/atomic_file.hpp"
#include "study/campaign/run_parameters.hpp"
#include "study/run/settled_column.hpp"
#include "study/store/state_file.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::slurp;
using talus_test::write_bytes;

namespace {

const talus_test::Scratch scratch("settled_column");

Params small_column() {
  Params p;
  p.particles = 40, p.dt_factor = 0.03, p.settle_rest_velocity = 0.01;
  return p;
}

Simulation settled(const Params& p) {
  Simulation sim(p, 1);
  sim.build_column();
  EXPECT_EQ(sim.settle({}), Outcome::AtRest) << sim.failure();
  return sim;
}

}  // namespace

TEST(SettledColumn, BenchCachesItsColumnAsTheStoreDoes) {
  const fs::path d = scratch.fresh_dir("bench");
  const Params p = small_column();
  const BenchResult first = run_bench(p, 2, 1, d.string());
  EXPECT_FALSE(first.settled_from_cache);
  const std::string id = settle_id(p);
  ASSERT_EQ(talus_test::tree(d), std::set<std::string>{id + ".bin"});
  std::string why;
  EXPECT_TRUE(unpack_state(slurp(d / (id + ".bin")), "settled", id, &why)) << why;
  // A store's settled column is a bench column: read by the same function, in phase Settled.
  auto column = read_settled_column(settled_column_path(d.string(), id), id, 1, {});
  ASSERT_TRUE(column);
  EXPECT_EQ(column->phase(), Phase::Settled);
  EXPECT_EQ(settle_signature(column->params()), settle_signature(p));
  EXPECT_TRUE(run_bench(p, 2, 1, d.string()).settled_from_cache);
}

TEST(SettledColumn, AKeptColumnIsTheOneReadBack) {
  const fs::path d = scratch.fresh_dir("kept");
  const Params p = small_column();
  const std::string id = settle_id(p), path = settled_column_path(d.string(), id);
  const Simulation sim = settled(p);
  const Simulation kept = keep_settled_column(sim, path, id, 1, {});
  EXPECT_EQ(simulation_bytes(kept), simulation_bytes(sim));
  auto back = read_settled_column(path, id, 2, {});
  ASSERT_TRUE(back);
  EXPECT_EQ(simulation_bytes(*back), simulation_bytes(kept));
  // Without a path: the same bits, and nothing written.
  EXPECT_EQ(simulation_bytes(keep_settled_column(sim, "", id, 1, {})), simulation_bytes(sim));
  EXPECT_EQ(talus_test::tree(d), std::set<std::string>{id + ".bin"});
}

TEST(SettledColumn, ADamagedOrForeignFileIsSaidAndRemoved) {
  const fs::path d = scratch.fresh_dir("damaged");
  const Params p = small_column();
  const std::string id = settle_id(p), path = settled_column_path(d.string(), id);
  keep_settled_column(settled(p), path, id, 1, {});
  const std::string bytes = slurp(path);
  std::vector<std::string> said;
  auto on_event = [&](const std::string& e) { said.push_back(e); };

  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x5a);
  write_bytes(path, flipped);
  EXPECT_FALSE(read_settled_column(path, id, 1, on_event));
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("checksum mismatch"), std::string::npos) << said[0];
  EXPECT_FALSE(fs::exists(path));

  write_bytes(path, bytes);  // another column's file under this name
  EXPECT_FALSE(read_settled_column(path, "0123456789abcdef", 1, on_event));
  ASSERT_EQ(said.size(), 2u);
  EXPECT_NE(said[1].find("belongs to " + id), std::string::npos) << said[1];
  EXPECT_FALSE(fs::exists(path));

  EXPECT_FALSE(read_settled_column(path, id, 1, on_event));  // none: nothing to say
  EXPECT_EQ(said.size(), 2u);
}
