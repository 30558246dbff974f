#pragma once
// Transparent huge pages for the process's big allocations. A 173k-vertex solve allocates
// hundreds of MiB (factor, cells, frames); touched for the first time in 4 KiB pages each
// page is a fault, and on this project's virtual machines a fault costs microseconds, which
// showed as 2-6x slower precompute phases than their instruction counts. glibc (≥ 2.35)
// advises huge pages for its mappings when the tunable glibc.malloc.hugetlb=1 is set, but it
// reads tunables only at start-up: hence one re-exec of the program with the tunable set.
// Thread-safety: call first thing in main, before any thread exists.
namespace arapedit {

/// Re-executes the program with glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES when the kernel
/// offers transparent huge pages (mode "always" or "madvise") and the variable is not set yet.
/// Returns normally (nothing changed) when that is not possible, in sanitizer builds, or when
/// ARAPEDIT_NO_HUGE_PAGES is set.
void reexec_with_huge_pages(char** argv);

}  // namespace arapedit
