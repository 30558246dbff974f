#include "live/thread_priority.h"

#include <cerrno>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace arapedit {

#if defined(__linux__)
namespace {
// On Linux, PRIO_PROCESS with a thread id addresses that one thread (nice is per thread).
id_t this_thread_id() { return static_cast<id_t>(syscall(SYS_gettid)); }
}  // namespace

int this_thread_nice() {
  errno = 0;
  return getpriority(PRIO_PROCESS, this_thread_id());
}

bool lower_this_thread_priority(int increment) {
  if (increment <= 0) return increment == 0;
  const int now = this_thread_nice();
  return setpriority(PRIO_PROCESS, this_thread_id(), now + increment) == 0;
}
#else
int this_thread_nice() { return 0; }
bool lower_this_thread_priority(int increment) { return increment == 0; }
#endif

}  // namespace arapedit
