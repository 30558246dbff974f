// The factorizer's latest-wins queue and its stop: what runs, what is published, what is dropped.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "live/background_factorizer.h"
#include "live_test_support.h"

namespace {

using arapedit::BackgroundFactorizer;

// Holds the helper inside before_job until released, and records which jobs started.
struct Gate {
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::uint64_t> started;
  bool open = false;

  void before_job(std::uint64_t id) {
    std::unique_lock lock(mutex);
    started.push_back(id);
    cv.notify_all();
    cv.wait(lock, [&] { return open; });
  }
  void wait_started(std::size_t n) {
    std::unique_lock lock(mutex);
    REQUIRE(cv.wait_for(lock, std::chrono::seconds(30), [&] { return started.size() >= n; }));
  }
  void release() {
    std::lock_guard lock(mutex);
    open = true;
    cv.notify_all();
  }
};

BackgroundFactorizer::Job job_for(const arapedit::test::BarCase& bar, std::uint64_t id) {
  BackgroundFactorizer::Job job;
  job.id = id;
  job.mesh = bar.mesh;
  job.settings.threads = 1;
  job.constrained = bar.constrained;
  return job;
}

}  // namespace

TEST_CASE("BackgroundFactorizer: a job queued behind a running one is dropped by a stop, not run") {
  const auto bar = arapedit::test::make_bar_case(8, 2, 4.0);
  Gate gate;
  std::atomic<int> published{0};
  {
    BackgroundFactorizer factorizer([&] { ++published; }, [&](std::uint64_t id) { gate.before_job(id); });
    factorizer.submit(job_for(bar, 1));
    gate.wait_started(1);
    factorizer.submit(job_for(bar, 2));  // queued while job 1 runs
    factorizer.request_stop();
    gate.release();
  }  // joins: job 1 finishes, job 2 must not start
  CHECK(gate.started == std::vector<std::uint64_t>{1});
  CHECK(published == 0);  // job 1 was stopped and superseded: its result is discarded
}

TEST_CASE("BackgroundFactorizer: latest wins; a superseded result is never published") {
  const auto bar = arapedit::test::make_bar_case(8, 2, 4.0);
  Gate gate;
  std::atomic<int> published{0};
  BackgroundFactorizer factorizer([&] { ++published; }, [&](std::uint64_t id) { gate.before_job(id); });
  factorizer.submit(job_for(bar, 1));
  gate.wait_started(1);
  factorizer.submit(job_for(bar, 2));
  factorizer.submit(job_for(bar, 3));  // replaces 2 in the queue
  gate.release();
  gate.wait_started(2);
  std::optional<BackgroundFactorizer::Result> result;
  for (int i = 0; i < 30000 && !result; ++i) {
    result = factorizer.take_result();
    if (!result) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(result);
  CHECK(result->id == 3);
  CHECK(result->error.empty());
  REQUIRE(result->solver);
  CHECK(result->reused_precompute);  // same mesh and settings as job 1: only the factorization ran
  CHECK(gate.started == std::vector<std::uint64_t>{1, 3});
  CHECK(published == 1);
}
