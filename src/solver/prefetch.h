#pragma once
// A software prefetch for the solver's loops whose next addresses come from an index stream
// (the hardware prefetcher only follows strides).
// Thread-safety: a pure function.

namespace arapedit {

/// Asks for the cache line holding `address` (into all levels). GCC 12 deleted loops of
/// __builtin_prefetch once they were inlined (seen in the object code); the asm statement stays.
inline void prefetch_line(const void* address) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(address)));
#else
  __builtin_prefetch(address, 0, 3);
#endif
}

/// The same for data read once and not again soon (a streamed array): the line comes into
/// L1 displacing as little as the CPU allows of what L2 and L3 hold.
inline void prefetch_line_once(const void* address) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetchnta %0" : : "m"(*static_cast<const char*>(address)));
#else
  __builtin_prefetch(address, 0, 0);
#endif
}

}  // namespace arapedit
