// The status of a run, and the word each one is written as (the run file's `status` attribute, the
// store's /summary column, `talus summary` and `talus status`; docs/store.md). The words never change:
// files written by any version of Talus read the same.
#pragma once
#include <optional>
#include <string>

namespace talus {

enum class RunStatus {
  done,     // the column collapsed and came to rest ("done")
  stable,   // the column stood ("stable")
  failed,   // the run failed: no final numbers ("failed")
  pending,  // no run file yet (only in /summary; "pending")
  running,  // pending, with a runner on it now (only in `talus summary`; "running")
};

const char* status_word(RunStatus s);
// The status a word names; nothing for a word that is none.
std::optional<RunStatus> status_of_word(const std::string& word);
// The status of a run that ended with the engine outcome `outcome` (outcome_name(): at_rest, stable, or a
// failure).
RunStatus status_of_outcome(const std::string& outcome);

// A finished run that is a result: done or stable.
inline bool is_result(RunStatus s) { return s == RunStatus::done || s == RunStatus::stable; }

}  // namespace talus
