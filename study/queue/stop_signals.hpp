// SIGINT/SIGTERM/SIGHUP: the first one asks every running job to checkpoint and stop (the command then
// exits 130); a second one ends the process at once (the last checkpoints still resume). SIGHUP is a
// closed terminal or ssh connection, so it is a stop request like the others.
// SIGPIPE is ignored: a closed stdout (`talus run | head`) is seen as EPIPE by flush_stdout(), which asks
// to stop in the same way and says why on stderr.
#pragma once
#include <atomic>

namespace talus {

void install_stop_handlers();
const std::atomic<bool>& stop_requested();
int stop_signal();  // the signal that asked to stop, 0 if none (SIGPIPE: stdout was closed)

// fflush(stdout); when stdout is a pipe whose reader has gone (EPIPE), a stop request (once, with a line
// on stderr): the running jobs checkpoint and the command exits 130, as on SIGTERM.
void flush_stdout();

}  // namespace talus
