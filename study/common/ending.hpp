// How the work of a command ended, and where it writes to the user: the layers below cli/ return an
// Ending and write to the streams of a Console they are given; cli/ alone turns an Ending into the
// process's exit code (cli/exit_codes.hpp) and chooses the streams (stdout and stderr).
#pragma once
#include <cstdio>
#include <string>

namespace talus {

enum class Ending {
  ok,         // done
  failed,     // a run failed (or some are left unfinished)
  bad_input,  // refused before any work (nothing written)
  no_memory,  // a run ran out of memory: nothing lost, the same command goes on once memory is freed
  no_space,   // the disk is full: nothing lost, the same command goes on once space is freed
  stopped,    // stopped by a signal: the same command resumes
};

// The two streams a command writes to: `out` its report, `err` its warnings and refusals.
struct Console {
  std::FILE* out;
  std::FILE* err;
};

// "talus: <message>" on the console's error stream.
inline void say_error(const Console& io, const std::string& message) {
  std::fprintf(io.err, "talus: %s\n", message.c_str());
}

// Bad input: the message, and the ending that says so.
inline Ending refuse(const Console& io, const std::string& message) {
  say_error(io, message);
  return Ending::bad_input;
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

}  // namespace talus
