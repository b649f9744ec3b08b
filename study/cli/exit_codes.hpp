// What every `talus` subcommand shares: the exit codes and the one place an Ending
// (common/ending.hpp) becomes one, the console (stdout for reports, stderr for errors), the error line
// (refuse(): with exit code 2), and the two steps that turn bad input or a busy store into exit code 2.
#pragma once
#include <cstdio>
#include <optional>
#include <string>

#include "study/campaign/campaign_file.hpp"
#include "study/common/atomic_file.hpp"
#include "study/common/ending.hpp"
#include "study/store/lock.hpp"

namespace talus::cli {

// 75 is sysexits' EX_TEMPFAIL: the disk is full; nothing is lost and the same command, once space is
// freed, goes on where it stopped. 71 (sysexits' EX_OSERR) is the same for memory: a run ran out of it.
constexpr int kExitOk = 0, kExitFailed = 1, kExitInput = 2, kExitNoMemory = 71, kExitNoSpace = 75,
              kExitStopped = 130;

constexpr int exit_code(Ending e) {
  switch (e) {
    case Ending::ok: return kExitOk;
    case Ending::failed: return kExitFailed;
    case Ending::bad_input: return kExitInput;
    case Ending::no_memory: return kExitNoMemory;
    case Ending::no_space: return kExitNoSpace;
    case Ending::stopped: return kExitStopped;
  }
  return kExitFailed;
}

// Every command reports on stdout and says what went wrong on stderr.
inline Console console() { return {stdout, stderr}; }

inline void error(const std::string& message) { say_error(console(), message); }

// Bad input: the message, and the exit code that says so.
inline int refuse(const std::string& message) {
  error(message);
  return kExitInput;
}

inline std::optional<CampaignSpec> load_campaign_or_report(const std::string& path) {
  return talus::load_campaign_or_report(path, console());
}

inline bool lock_or_report(std::optional<StoreLock>& lock, const std::string& lock_path, const std::string& store,
                           const std::string& folder) {
  return talus::lock_or_report(lock, lock_path, store, folder, console());
}

}  // namespace talus::cli
