// The container of a run's state on disk: a checkpoint (<store>.d/checkpoints/<run_id>.ckpt) or a
// settled column (study/run/settled_column.hpp). Magic, kind, run or settle id, wall seconds so far, the
// Simulation bytes, the recorder bytes, the capture and profile bytes when there are any, and an xxh64 of
// all of it (a torn or foreign file is detected and ignored).
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "engine/simulation.hpp"

namespace talus {

struct StateFile {
  std::string kind;        // "checkpoint" | "settled"
  std::string id;          // run id (checkpoint) or settle id (settled)
  double wall_s = 0;
  std::string simulation;  // Simulation::save bytes
  std::string recorder;    // CollapseRecorder::save bytes ("" for a settled column)
  std::string capture;     // CaptureRecorder::save bytes: only for a run with snapshots or cracks, and
                           // only then written (a file without it is the format from before)
  std::string profile;     // RunTimer::save bytes (study/run/run_profile.hpp), after the capture (an empty
                           // capture then); files without it read as before
};
std::string pack_state(const StateFile& s);
// nullopt (and why) when `bytes` is not a complete state file of this kind and id.
std::optional<StateFile> unpack_state(const std::string& bytes, const std::string& kind, const std::string& id,
                                      std::string* why);

// The state file at `path`, or nullopt: none there, or one that is not a state file of this kind and id
// (then said to `on_event`, when set, and removed).
std::optional<StateFile> read_state_file(const std::string& path, const std::string& kind, const std::string& id,
                                         const std::function<void(const std::string&)>& on_event);

// Simulation::save as bytes, and Simulation::load from them.
std::string simulation_bytes(const Simulation& sim);
Simulation simulation_from_bytes(const std::string& bytes, int threads);

}  // namespace talus
