// How the threads of a run wait for each other when the cores are shared with other work. libgomp's
// default spins about 300 000 rounds at every barrier before it sleeps: a two-thread run beside one
// other busy process then runs several times below its quiet speed (docs/performance.md, "Waiting
// at barriers on a shared machine"). GOMP_SPINCOUNT=5000 (spin that many rounds, then sleep) is as
// fast on free cores and no slower than OMP_WAIT_POLICY=passive on shared ones; the kernel's own
// split barrier reads the same variable (engine/stepper.cpp, Stepper::spin_limit).
//
// libgomp reads its environment once, when the library is loaded, before main() runs: setting the
// variable in main() is too late for it. So talus, when the user set neither GOMP_SPINCOUNT nor
// OMP_WAIT_POLICY, sets GOMP_SPINCOUNT and executes itself again (same pid, same arguments) before it
// does anything else. A variable the user set is left as it is.
#pragma once
#include <string>

namespace talus {

inline constexpr const char* kTalusSpinCount = "5000";

// First thing in main(): may replace the process image (execv of its own binary) once; returns when
// nothing needs doing or the exec failed (then the kernel's barrier still reads the count; libgomp's
// own barriers keep their default).
void choose_wait_policy(char** argv);

// One line for `talus bench`: what the waiting threads do and who chose it.
std::string wait_policy_text();

}  // namespace talus
