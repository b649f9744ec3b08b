// The settled-column cache. A settled column (a Simulation in phase Settled) depends only on the
// parameters up to settling (settle_signature, engine/params.hpp), so every run with the same settle_id
// (study/campaign/run_parameters.hpp) starts from one: it is kept as a state file of kind "settled"
// (study/store/state_file.hpp) named <dir>/<settle_id>.bin. A store keeps its columns in <store>.d/settled/;
// `talus bench` and the bench tools keep theirs in .cache/bench/ (talus bench --cache DIR).
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "engine/simulation.hpp"
#include "study/store/store_paths.hpp"

namespace talus {


// The column cached at `path`, or nullopt when there is none. A damaged or foreign file, or one that
// does not load (e.g. written by another version of talus), is said to `on_event` (when set) and removed.
std::optional<Simulation> read_settled_column(const std::string& path, const std::string& settle_id, int threads,
                                              const std::function<void(const std::string&)>& on_event);

// Caches the settled column `sim` at `path` ("" for nowhere) and returns it as loaded back from the cached
// bytes: a run that settled its own column steps through the same bits as one that found it cached. The
// cache only saves work: a failed write (e.g. two array tasks of talus submit on two nodes writing the
// same column at once) is only said to `on_event`; a full disk (NoSpace) is thrown.
Simulation keep_settled_column(const Simulation& sim, const std::string& path, const std::string& settle_id,
                               int threads, const std::function<void(const std::string&)>& on_event);

}  // namespace talus
