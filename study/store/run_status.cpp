#include "study/store/run_status.hpp"

namespace talus {

const char* status_word(RunStatus s) {
  switch (s) {
    case RunStatus::done: return "done";
    case RunStatus::stable: return "stable";
    case RunStatus::failed: return "failed";
    case RunStatus::pending: return "pending";
    case RunStatus::running: return "running";
  }
  return "failed";
}

std::optional<RunStatus> status_of_word(const std::string& word) {
  for (RunStatus s : {RunStatus::done, RunStatus::stable, RunStatus::failed, RunStatus::pending, RunStatus::running})
    if (word == status_word(s)) return s;
  return std::nullopt;
}

RunStatus status_of_outcome(const std::string& outcome) {
  if (outcome == "at_rest") return RunStatus::done;
  if (outcome == "stable") return RunStatus::stable;
  return RunStatus::failed;
}

}  // namespace talus
