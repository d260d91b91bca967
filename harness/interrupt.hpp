#pragma once
// SIGINT and SIGTERM end a run in order (controller first, the rig's safe state recorded, then emulator and bus)
// instead of ending the harness on the spot with its children orphaned. A second signal ends it as usual; the
// children then go by their parent-death signal.

namespace pta::harness {

/// From now on the first SIGINT or SIGTERM only sets the flag below.
void catch_interrupts();
/// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none did.
[[nodiscard]] int interrupt_signal();

} // namespace pta::harness
