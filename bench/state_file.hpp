// What the bench tools that read a campaign's state files share: loading one by its path, and what holds
// a grain (its contacts and bonds).
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "study/run/run_job.hpp"

namespace talus::bench {

// <store>.d/checkpoints/<run_id>.ckpt, or (with allow_settled) <store>.d/settled/<id>.bin: the id is the file
// name up to its first '.'. Exits with the reason when the file is not such a state file.
inline Simulation load_state_file(const std::string& path, int threads, bool allow_settled, const char* tool,
                                  std::string* id_out = nullptr) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string id = path.substr(path.find_last_of('/') + 1);
  id = id.substr(0, id.find('.'));
  const bool settled = allow_settled && path.size() > 4 && path.substr(path.size() - 4) == ".bin";
  std::string why;
  const auto st = unpack_state(bytes, settled ? "settled" : "checkpoint", id, &why);
  if (!st) {
    std::fprintf(stderr, "%s: %s: %s\n", tool, path.c_str(), why.c_str());
    std::exit(1);
  }
  if (id_out) *id_out = id;
  std::istringstream s(st->simulation, std::ios::binary);
  return Simulation::load(s, threads);
}

// The pairs of slot k that hold it: in contact (gap < 0) or bonded.
struct Hold {
  int32_t other;  // slot of the other grain
  double gap;
  bool bonded;
};
inline std::vector<Hold> what_holds(const Simulation& sim, std::size_t k) {
  const Particles& q = sim.particles();
  const PairList& pl = sim.pairs();
  std::vector<Hold> out;
  for (int32_t e = pl.inc_start()[k]; e < pl.inc_start()[k + 1]; ++e) {
    const int32_t pq = pl.inc_pair()[e] >> 1, a = pl.first()[pq], b = pl.second()[pq];
    const double gap = std::hypot(q.x[b] - q.x[a], q.z[b] - q.z[a]) - q.radius[a] - q.radius[b];
    if (gap < 0 || pl.bonded()[pq]) out.push_back({std::size_t(a) == k ? b : a, gap, pl.bonded()[pq] != 0});
  }
  return out;
}

}  // namespace talus::bench
