#pragma once
// Lowering the scheduling priority of the calling thread, so the live session's solver threads
// take only the CPU the UI and the renderer (llvmpipe's rasteriser threads, on a machine
// without a GPU) leave free: on 2 cores both want all of it, and a frame that waits for CPU is
// a stutter while an iteration that waits is only a little later.
// Thread-safety: affects the calling thread only (and threads it creates afterwards, which
// inherit the priority on Linux).
namespace arapedit {

/// Raises the calling thread's nice value by `increment` (0 = no change; clamped by the OS at
/// 19). Returns false where per-thread priorities are unsupported or the call fails; the
/// thread then keeps running at its old priority (never an error: priority is a preference).
bool lower_this_thread_priority(int increment);

/// The calling thread's nice value (for tests).
int this_thread_nice();

}  // namespace arapedit
