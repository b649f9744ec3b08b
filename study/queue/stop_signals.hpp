// SIGINT/SIGTERM/SIGHUP: the first one asks every running job to checkpoint and stop (the command then
// exits 130); a second one ends the process at once (the last checkpoints still resume). SIGHUP is a
// closed terminal or ssh connection, so it is a stop request like the others.
// SIGPIPE is ignored: a closed stdout (`talus run | head`) is seen as EPIPE where cli/ flushes it
// (cli/terminal.hpp), which asks to stop in the same way (request_stop) and says why.
#pragma once
#include <atomic>

namespace talus {

void install_stop_handlers();
const std::atomic<bool>& stop_requested();
int stop_signal();  // the signal that asked to stop, 0 if none (SIGPIPE: stdout was closed)

// A stop request as if `signal` had come: it becomes stop_signal() unless a stop was asked already.
void request_stop(int signal);

}  // namespace talus
