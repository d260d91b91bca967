#pragma once
// SIGINT and SIGTERM end a run in order (controller first, the rig's safe state recorded, then emulator and bus)
// instead of ending the harness on the spot with its children orphaned. A second signal ends it as usual; the
// children then go by their parent-death signal.

#include <csignal>

namespace pta::harness {

/// From now on the first SIGINT or SIGTERM only sets the flag below.
void catch_interrupts();
/// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none did.
[[nodiscard]] int interrupt_signal();

/// catch_interrupts for one call of a library (pta.run in a Python program): while it lives, SIGINT and SIGTERM stop
/// the run in order as they do the command's; at its end the process's own handlers (Python's) are back and the flag
/// is cleared for the next call.
class InterruptsCaught {
public:
  InterruptsCaught();
  ~InterruptsCaught();
  InterruptsCaught(const InterruptsCaught&) = delete;
  InterruptsCaught& operator=(const InterruptsCaught&) = delete;

private:
  struct sigaction interrupt_ {};
  struct sigaction terminate_ {};
};

} // namespace pta::harness
