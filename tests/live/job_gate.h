#pragma once
// JobGate: holds a helper thread inside a job until the test releases it, and records which
// jobs started, so a test can submit more while one is known to be running.
#include <doctest/doctest.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

namespace arapedit::test {

struct JobGate {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::uint64_t> started;
  bool open = false;

  /// On the helper: records `id`, then blocks until release().
  void enter(std::uint64_t id) {
    std::unique_lock lock(mutex);
    started.push_back(id);
    cv.notify_all();
    cv.wait(lock, [&] { return open; });
  }
  /// Until `n` jobs have entered (fails the test after 30 s).
  void wait_started(std::size_t n) {
    std::unique_lock lock(mutex);
    REQUIRE(cv.wait_for(lock, std::chrono::seconds(30), [&] { return started.size() >= n; }));
  }
  void release() {
    std::lock_guard lock(mutex);
    open = true;
    cv.notify_all();
  }
  /// Jobs that enter from now on block again.
  void close() {
    std::lock_guard lock(mutex);
    open = false;
  }
  std::vector<std::uint64_t> started_jobs() {
    std::lock_guard lock(mutex);
    return started;
  }
};

}  // namespace arapedit::test
