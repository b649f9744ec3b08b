// SIGINT/SIGTERM: the first one asks every running job to checkpoint and stop (the command then
// exits 130); a second one ends the process at once (the last checkpoints still resume).
#pragma once
#include <atomic>

namespace talus {

void install_stop_handlers();
const std::atomic<bool>& stop_requested();
int stop_signal();  // the signal that asked to stop, 0 if none

}  // namespace talus
