// The solver's fork-join pool: chunks cover the range once, errors reach the caller, and
// dispatches arrive whether the workers are still spinning or already asleep.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include "solver/parallel_for.h"

using arapedit::ParallelFor;

namespace {

// Every index of [0, n) visited exactly once, by the chunks of one run().
bool covers_once(ParallelFor& pool, std::size_t n) {
  std::vector<std::atomic<int>> visits(n);
  pool.run(n, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) visits[i].fetch_add(1);
  });
  for (auto& v : visits)
    if (v.load() != 1) return false;
  return true;
}

}  // namespace

TEST_CASE("parallel_for: chunks cover the range once, on every thread count") {
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    ParallelFor pool(threads);
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{6}, std::size_t{1000}})
      CHECK(covers_once(pool, n));
    std::atomic<int> chunks{0};
    pool.run(1000, [&](std::size_t, std::size_t, int) { chunks.fetch_add(1); });
    CHECK(chunks.load() == threads);
  }
}

TEST_CASE("parallel_for: back-to-back dispatches and dispatches after the workers fell asleep") {
  ParallelFor pool(2);
  // Back to back: the worker is still spinning when each dispatch comes. A lost wakeup hangs
  // here and a dispatch read twice or skipped breaks the sum.
  long long total = 0;
  for (int k = 0; k < 20000; ++k) {
    std::atomic<long long> sum{0};
    pool.run(64, [&](std::size_t begin, std::size_t end, int) {
      long long s = 0;
      for (std::size_t i = begin; i < end; ++i) s += static_cast<long long>(i);
      sum.fetch_add(s);
    });
    total += sum.load();
  }
  CHECK(total == 20000LL * (63 * 64 / 2));
  // After gaps longer than the spin: the worker sleeps and must be woken each time.
  for (int k = 0; k < 5; ++k) {
    std::this_thread::sleep_for(ParallelFor::kSpin * 3);
    CHECK(covers_once(pool, 100));
  }
  // The caller sleeps too when a chunk outlasts the spin, and is woken by the last worker.
  std::atomic<bool> worker_ran{false};
  pool.run_beside([] {}, [&] {
    std::this_thread::sleep_for(ParallelFor::kSpin * 5);
    worker_ran.store(true);
  });
  CHECK(worker_ran.load());
}

TEST_CASE("parallel_for: an exception in any chunk reaches the caller, and the pool goes on") {
  ParallelFor pool(2);
  CHECK_THROWS_WITH_AS(pool.run(100, [](std::size_t begin, std::size_t, int) {
                         if (begin > 0) throw std::runtime_error("worker chunk failed");
                       }),
                       "worker chunk failed", std::runtime_error);
  // The caller's own exception waits for the worker: the body must outlive every chunk.
  std::atomic<bool> worker_finished{false};
  CHECK_THROWS_WITH_AS(pool.run_beside([] { throw std::runtime_error("caller side failed"); },
                                       [&] {
                                         std::this_thread::sleep_for(ParallelFor::kSpin * 5);
                                         worker_finished.store(true);
                                       }),
                       "caller side failed", std::runtime_error);
  CHECK(worker_finished.load());
  // Both sides throw: the caller's exception wins.
  CHECK_THROWS_WITH_AS(pool.run_beside([] { throw std::runtime_error("caller"); },
                                       [] { throw std::runtime_error("worker"); }),
                       "caller", std::runtime_error);
  CHECK(covers_once(pool, 1000));  // the failed dispatches left no stale error or count behind
  ParallelFor three(3);
  CHECK_THROWS_WITH_AS(three.run(300, [](std::size_t begin, std::size_t, int chunk) {
                         if (chunk == 2 && begin > 0) throw std::runtime_error("third chunk failed");
                       }),
                       "third chunk failed", std::runtime_error);
  CHECK(covers_once(three, 300));
}
