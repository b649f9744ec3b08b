// Free cores (docs/campaigns.md, "The queue's order and its cores"): a campaign of two runs on jobs 2 x
// threads 1, one short and one long. Once the short one has finished and no run is left to start, the
// long one takes the free core: the log says so and its run file records 2 threads (on cores loaded by
// other work it may go back to one, ThreadTrial, and that changes no bit either). Its results are the
// same bits as the same run on one thread from start to end: every dataset and every attribute of its run
// file (the time it took, its threads, when it was written and its timing profile aside) is compared byte
// for byte, as h5diff would.
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "study/store/store.hpp"
#include "scratch.hpp"
#include "talus_exec.hpp"

namespace fs = std::filesystem;
using namespace talus;
using talus_test::Exec;
using talus_test::run_talus;

namespace {

const talus_test::Scratch scratch("free_cores");

// Two runs of one settled column (hold_tff acts after settling; the long one holds 10 tau_ff, so that on a
// quiet machine it still runs for several ticks after the short one has ended): 600 grains, the fewest that take a
// second thread (CoreShare::kGrainsPerThread), with the fast time step.
const char* kCampaign =
    "name: free-cores\n"
    "defaults:\n"
    "  particles: 600\n"
    "  dt_factor: 0.05\n"
    "  settle_rest_velocity: 0.01\n"
    "runs:\n"
    "  - {hold_tff: 0.2}\n"
    "  - {hold_tff: 10, bo: 5}\n";
// The long run alone.
const char* kLongAlone =
    "name: free-cores\n"
    "defaults:\n"
    "  particles: 600\n"
    "  dt_factor: 0.05\n"
    "  settle_rest_velocity: 0.01\n"
    "runs:\n"
    "  - {hold_tff: 10, bo: 5}\n";

// Every object's attributes and every dataset's bytes under `root` of an HDF5 file, by path; the
// attributes named in `skip` (and everything under a group named "profile": timings) left out.
std::map<std::string, std::string> contents(const std::string& file, const std::set<std::string>& skip) {
  std::map<std::string, std::string> out;
  struct Ctx {
    std::map<std::string, std::string>* out;
    const std::set<std::string>* skip;
  } ctx{&out, &skip};
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  if (f < 0) return out;
  auto visit = [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    auto& c = *static_cast<Ctx*>(data);
    const std::string path = name;
    if (path.find("profile") != std::string::npos) return 0;
    const hid_t o = H5Oopen(root, name, H5P_DEFAULT);
    for (hsize_t k = 0; k < info->num_attrs; ++k) {
      const hid_t a = H5Aopen_by_idx(o, ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT);
      char an[256] = {};
      H5Aget_name(a, sizeof an, an);
      if (!c.skip->count(an)) {
        const hid_t t = H5Aget_type(a);
        std::string bytes(H5Aget_storage_size(a), '\0');
        H5Aread(a, t, bytes.data());
        (*c.out)[path + "@" + an] = bytes;
        H5Tclose(t);
      }
      H5Aclose(a);
    }
    if (info->type == H5O_TYPE_DATASET) {
      const hid_t t = H5Dget_type(o);
      const hid_t s = H5Dget_space(o);
      const hssize_t n = H5Sget_simple_extent_npoints(s);
      std::string bytes(static_cast<std::size_t>(n) * H5Tget_size(t), '\0');
      if (n > 0) H5Dread(o, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
      (*c.out)[path] = bytes;
      H5Sclose(s), H5Tclose(t);
    }
    H5Oclose(o);
    return 0;
  };
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &ctx);
  H5Fclose(f);
  return out;
}

std::string long_run_file(const fs::path& store_dir) {
  for (const auto& e : fs::directory_iterator(store_dir / "runs"))
    if (e.path().extension() == ".h5" && read_run_file(e.path().string(), false).engine.hold_tff > 1) return e.path();
  return "";
}

}  // namespace

TEST(FreeCores, ALongRunTakesTheFinishedRunsCoreAndKeepsItsBits) {
  const fs::path both = scratch.fresh_dir("both"), alone = scratch.fresh_dir("alone");
  std::ofstream(both / "c.yaml") << kCampaign;
  std::ofstream(alone / "c.yaml") << kLongAlone;
  Exec e = run_talus({"run", "c.yaml", "--store", "s.h5", "--jobs", "2", "--threads", "1", "--checkpoint-minutes", "0"},
                     both.string());
  ASSERT_EQ(e.rc, 0) << e.out << e.err;
  const std::string log = talus_test::slurp((both / "s.log").string());
  EXPECT_NE(log.find("now on 2 thread(s)"), std::string::npos) << log;
  const std::string shared = long_run_file(both / "s.d");
  ASSERT_FALSE(shared.empty());
  EXPECT_EQ(read_run_file(shared, false).threads, 2) << "its run file records the threads it took";

  // The same run on one thread throughout (jobs 1 x threads 1: no core to take), from the same settled
  // column (copied: a cached column and one settled by the run step through the same bits).
  fs::create_directories(alone / "s.d" / "settled");
  for (const auto& f : fs::directory_iterator(both / "s.d" / "settled"))
    fs::copy_file(f.path(), alone / "s.d" / "settled" / f.path().filename());
  e = run_talus({"run", "c.yaml", "--store", "s.h5", "--jobs", "1", "--threads", "1", "--checkpoint-minutes", "0"},
                alone.string());
  ASSERT_EQ(e.rc, 0) << e.out << e.err;
  const std::string one = long_run_file(alone / "s.d");
  ASSERT_EQ(fs::path(one).filename(), fs::path(shared).filename()) << "the same run id";
  EXPECT_EQ(read_run_file(one, false).threads, 1);

  const std::set<std::string> not_results = {"wall_s", "threads", "written"};
  const auto a = contents(shared, not_results), b = contents(one, not_results);
  ASSERT_GT(a.size(), 40u);
  EXPECT_TRUE(a.count("runs/" + fs::path(one).stem().string() + "/series/front"));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [path, bytes] : a) {
    auto it = b.find(path);
    ASSERT_NE(it, b.end()) << path;
    EXPECT_TRUE(bytes == it->second) << path << " differs";
  }
}
