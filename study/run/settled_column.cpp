#include "study/run/settled_column.hpp"

#include "study/common/atomic_file.hpp"
#include "study/store/state_file.hpp"

namespace talus {

namespace {
constexpr char kKind[] = "settled";
}


std::optional<Simulation> read_settled_column(const std::string& path, const std::string& settle_id, int threads,
                                              const std::function<void(const std::string&)>& on_event) {
  auto st = read_state_file(path, kKind, settle_id, on_event);
  if (!st) return std::nullopt;
  try {
    return simulation_from_bytes(st->simulation, threads);
  } catch (const std::exception& e) {
    if (on_event) on_event("ignoring settled column " + path + ", which does not load (" + e.what() + ")");
    remove_file(path);
    return std::nullopt;
  }
}

Simulation keep_settled_column(const Simulation& sim, const std::string& path, const std::string& settle_id,
                               int threads, const std::function<void(const std::string&)>& on_event) {
  StateFile st;
  st.kind = kKind;
  st.id = settle_id;
  st.simulation = simulation_bytes(sim);
  if (!path.empty()) {
    try {
      write_file_atomic(path, pack_state(st));
    } catch (const NoSpace&) {
      throw;  // a full disk stops the campaign (the run stays pending), it does not fail the run
    } catch (const std::exception& e) {
      if (on_event) on_event("warning: the settled column was not cached: " + std::string(e.what()));
    }
    kill_point("settled_written");
  }
  return simulation_from_bytes(st.simulation, threads);
}

}  // namespace talus
