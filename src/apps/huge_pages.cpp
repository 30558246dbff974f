#include "apps/huge_pages.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace arapedit {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // the sanitizers bring their own allocator
#else
constexpr bool kSanitized = false;
#endif

bool kernel_offers_huge_pages() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(in, modes);
  return modes.find("[always]") != std::string::npos || modes.find("[madvise]") != std::string::npos;
}

}  // namespace

void reexec_with_huge_pages(char** argv) {
  if (kSanitized || std::getenv("ARAPEDIT_NO_HUGE_PAGES") || std::getenv("ARAPEDIT_HUGE_PAGES_ASKED")) return;
  const char* existing = std::getenv("GLIBC_TUNABLES");
  std::string tunables = existing ? existing : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos || !kernel_offers_huge_pages()) return;
  // Besides huge pages: keep buffers below 32 MiB in the heap (not one mmap each, unmapped on
  // free and faulted in afresh by the next), grow the heap 64 MiB at a time and give memory
  // back only above 256 MiB free at its top. The precompute allocates and frees many buffers
  // of a few MiB; reusing pages already touched halved the armadillo's weights phase.
  tunables += (tunables.empty() ? "" : ":") +
              std::string("glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:"
                          "glibc.malloc.top_pad=67108864:glibc.malloc.trim_threshold=268435456");
  // Marks the attempt first, so a failed or ignored re-exec can never loop.
  if (setenv("ARAPEDIT_HUGE_PAGES_ASKED", "1", 1) != 0 || setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // execv returned: carry on with ordinary pages (same behaviour, slower first touches).
  if (existing) {
    setenv("GLIBC_TUNABLES", existing, 1);
  } else {
    unsetenv("GLIBC_TUNABLES");
  }
}

}  // namespace arapedit
