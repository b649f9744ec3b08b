// What every `talus` subcommand shares: exit codes, the error line (refuse(): with exit code 2), and the
// two steps that turn bad input or a busy store into exit code 2 (study/cli.cpp, local_run.cpp, slurm.cpp).
#pragma once
#include <cstdio>
#include <optional>
#include <string>

#include "study/campaign_spec.hpp"
#include "study/fsutil.hpp"
#include "study/lock.hpp"

namespace talus::cli {

// 75 is sysexits' EX_TEMPFAIL: the disk is full; nothing is lost and the same command, once space is
// freed, goes on where it stopped. 71 (sysexits' EX_OSERR) is the same for memory: a run ran out of it.
constexpr int kExitOk = 0, kExitFailed = 1, kExitInput = 2, kExitNoMemory = 71, kExitNoSpace = 75,
              kExitStopped = 130;

inline void error(const std::string& message) { std::fprintf(stderr, "talus: %s\n", message.c_str()); }

// Bad input: the message, and the exit code that says so.
inline int refuse(const std::string& message) {
  error(message);
  return kExitInput;
}

// The message of a full disk (NoSpace's what(): the path, the space it needs and the space free).
inline std::string no_space_message(const std::string& what) {
  return what + ". Nothing is lost: the finished runs, the last checkpoints and the store are as they were, and "
                "the runs not finished are still pending. Free some space there, then run the same command "
                "again: it goes on from there";
}

// The message of a run that ran out of memory (`what`: which run).
inline std::string no_memory_message(const std::string& what) {
  return what + ". It is not recorded as failed: the finished runs, the last checkpoints and the store are as "
                "they were, and the runs not finished are still pending. Free some memory (or run fewer jobs at "
                "once: --jobs), then run the same command again: it goes on from there";
}

// The validated campaign, or nothing after printing its InputError (file:line: key: message).
inline std::optional<CampaignSpec> load_campaign_or_report(const std::string& path) {
  try {
    return load_campaign(path);
  } catch (const InputError& e) {
    error(e.what());
    return std::nullopt;
  }
}

// Takes the store's lock (its lock file and its folder) into `lock`; false after printing who holds it.
inline bool lock_or_report(std::optional<StoreLock>& lock, const std::string& lock_path, const std::string& store,
                           const std::string& folder) {
  try {
    lock.emplace(lock_path, store, folder);
    return true;
  } catch (const LockBusy& e) {
    error(e.what());
    return false;
  } catch (const NoSpace&) {
    throw;
  } catch (const std::runtime_error& e) {  // a lock file that is a link, not a file, or cannot be made
    error(e.what());
    return false;
  }
}

}  // namespace talus::cli
