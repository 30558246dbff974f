// Anderson's step allocates nothing once its first step has sized its scratch: it runs on the
// solver thread at every drag frame. Its own binary: malloc itself is counted (Eigen allocates
// with malloc, std::function with operator new, which calls malloc), through glibc's
// __libc_malloc. Sanitizers replace malloc themselves: there the check is skipped.
#include <doctest/doctest.h>

#include <atomic>
#include <cstddef>

#include <Eigen/Core>

#include "allocation_counter.h"
#include "solver/anderson_acceleration.h"
#include "solver/parallel_for.h"

#if ARAPEDIT_COUNTS_ALLOCATIONS
namespace {
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
}  // namespace
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

TEST_CASE("Anderson: steps after the first allocate nothing, with and without a pool") {
  if (!arapedit::test::kCountsAllocations) {
    MESSAGE("skipped: a sanitizer replaces malloc");
    return;
  }
#if ARAPEDIT_COUNTS_ALLOCATIONS
  for (const int threads : {1, 2}) {
    CAPTURE(threads);
    arapedit::ParallelFor pool(threads);
    const Eigen::Index n = 40'003;  // above the pool's threshold: two threads really split it
    for (const int history : {1, 5, 50}) {
      CAPTURE(history);
      arapedit::AndersonAccelerator anderson(history, n);
      Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0), g(n), next(n);
      long during = 0;
      for (int step = 0; step < 3 * history + 10; ++step) {
        g = 0.9 * x + Eigen::VectorXd::Constant(n, 0.1);  // a contraction: steps are accelerated
        if (step == 1) {
          g_mallocs = 0;
          g_counting = true;
        }
        anderson.step(x, g, next, threads > 1 ? &pool : nullptr);
        x.swap(next);
      }
      g_counting = false;
      during = g_mallocs.load();
      CHECK(during == 0);
    }
  }
#endif
}
