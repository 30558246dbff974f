// LatestWinsWorker: which jobs run, which results are delivered under each policy, the stop,
// idleness, and where dropped results are freed.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "job_gate.h"
#include "live/latest_wins_worker.h"

using arapedit::LatestWinsWorker;
using arapedit::Superseded;
using namespace std::chrono_literals;

namespace {

// A result that records the thread it was freed on (moved-from ones record nothing).
struct TracedResult {
  std::uint64_t id = 0;
  std::shared_ptr<std::vector<std::thread::id>> freed_on;
  TracedResult() = default;
  TracedResult(std::uint64_t i, std::shared_ptr<std::vector<std::thread::id>> log) : id(i), freed_on(std::move(log)) {}
  TracedResult(TracedResult&& o) noexcept : id(o.id), freed_on(std::move(o.freed_on)) {}
  TracedResult& operator=(TracedResult&& o) noexcept {
    id = o.id;
    freed_on = std::move(o.freed_on);
    return *this;
  }
  ~TracedResult() {
    if (freed_on) freed_on->push_back(std::this_thread::get_id());
  }
};

struct Harness {
  arapedit::test::JobGate gate;
  std::atomic<int> published{0};
  std::thread::id helper;
  std::shared_ptr<std::vector<std::thread::id>> freed = std::make_shared<std::vector<std::thread::id>>();

  LatestWinsWorker<std::uint64_t, TracedResult>::Options options(Superseded policy) {
    return {.superseded = policy, .on_result = [this] { ++published; }, .thread_nice = 0};
  }
  TracedResult run(std::uint64_t id) {
    helper = std::this_thread::get_id();
    gate.enter(id);
    return {id, freed};
  }
};

template <class Worker>
std::optional<TracedResult> wait_result(Worker& worker) {
  REQUIRE(worker.wait_idle(30s));
  return worker.take();
}

}  // namespace

TEST_CASE("discard: a queued job is replaced, a superseded result is never delivered") {
  Harness h;
  LatestWinsWorker<std::uint64_t, TracedResult> worker([&](std::uint64_t& id) { return h.run(id); },
                                                       h.options(Superseded::discard));
  CHECK_FALSE(worker.busy());
  worker.submit(1);
  h.gate.wait_started(1);
  CHECK(worker.busy());
  worker.submit(2);
  worker.submit(3);  // replaces 2 in the queue
  h.gate.release();
  auto result = wait_result(worker);
  REQUIRE(result);
  CHECK(result->id == 3);
  CHECK(h.gate.started_jobs() == std::vector<std::uint64_t>{1, 3});
  CHECK(h.published == 1);
  CHECK_FALSE(worker.take());  // taken once
  CHECK_FALSE(worker.busy());
  // Job 1's result was dropped and freed on the helper, not on this thread.
  REQUIRE(h.freed->size() == 1);
  CHECK(h.freed->front() == h.helper);
}

TEST_CASE("discard: a finished result not yet taken is dropped by the next submit") {
  Harness h;
  h.gate.release();
  LatestWinsWorker<std::uint64_t, TracedResult> worker([&](std::uint64_t& id) { return h.run(id); },
                                                       h.options(Superseded::discard));
  worker.submit(1);
  REQUIRE(worker.wait_idle(30s));  // 1's result waits to be taken
  h.gate.close();
  worker.submit(2);
  h.gate.wait_started(2);
  CHECK_FALSE(worker.take());  // 1's result went with the submit; 2 is still running
  h.gate.release();
  auto result = wait_result(worker);
  REQUIRE(result);
  CHECK(result->id == 2);
  CHECK(h.published == 2);
}

TEST_CASE("deliver: a superseded job's result is kept until a newer one replaces it") {
  Harness h;
  LatestWinsWorker<std::uint64_t, TracedResult> worker([&](std::uint64_t& id) { return h.run(id); },
                                                       h.options(Superseded::deliver));
  worker.submit(1);
  h.gate.wait_started(1);
  worker.submit(2);
  h.gate.release();  // 1 finishes while 2 is queued: under discard its result would be dropped
  REQUIRE(worker.wait_idle(30s));
  CHECK(h.published == 2);
  auto result = worker.take();
  REQUIRE(result);
  CHECK(result->id == 2);  // 2 replaced 1 before it was taken
}

TEST_CASE("a stop drops the queued job and the running one's result") {
  Harness h;
  {
    LatestWinsWorker<std::uint64_t, TracedResult> worker([&](std::uint64_t& id) { return h.run(id); },
                                                         h.options(Superseded::deliver));
    worker.submit(1);
    h.gate.wait_started(1);
    worker.submit(2);  // queued while 1 runs
    worker.request_stop();
    CHECK(worker.busy());  // 1 still runs
    h.gate.release();
    REQUIRE(worker.wait_idle(30s));
    CHECK_FALSE(worker.take());
  }  // joins
  CHECK(h.gate.started_jobs() == std::vector<std::uint64_t>{1});
  CHECK(h.published == 0);
}

TEST_CASE("the destructor joins a running job without running the queued one") {
  // Jobs that say when they are destroyed: the stop drops the queued one (job 2) before the
  // helper can take it, so the gate opens only once that has happened, whatever the timing.
  struct Job {
    std::uint64_t id = 0;
    std::shared_ptr<std::atomic<bool>> dropped;
    Job(std::uint64_t i, std::shared_ptr<std::atomic<bool>> d) : id(i), dropped(std::move(d)) {}
    Job(Job&& o) noexcept : id(o.id), dropped(std::move(o.dropped)) {}
    Job& operator=(Job&& o) noexcept {
      id = o.id;
      dropped = std::move(o.dropped);
      return *this;
    }
    ~Job() {
      if (dropped && id == 2) dropped->store(true);
    }
  };
  Harness h;
  auto dropped = std::make_shared<std::atomic<bool>>(false);
  std::thread releaser;
  {
    LatestWinsWorker<Job, TracedResult> worker([&](Job& job) { return h.run(job.id); },
                                               {.superseded = Superseded::discard, .on_result = [&] { ++h.published; },
                                                .thread_nice = 0});
    worker.submit(Job(1, dropped));
    h.gate.wait_started(1);
    worker.submit(Job(2, dropped));
    releaser = std::thread([&] {
      while (!dropped->load()) std::this_thread::sleep_for(1ms);
      h.gate.release();
    });
  }  // ~LatestWinsWorker: stop (drops job 2), then join (job 1 finishes once the gate opens)
  releaser.join();
  CHECK(h.gate.started_jobs() == std::vector<std::uint64_t>{1});
  CHECK(h.published == 0);
}

TEST_CASE("a submit after the stop is dropped: the worker stays idle") {
  Harness h;
  h.gate.release();
  LatestWinsWorker<std::uint64_t, TracedResult> worker([&](std::uint64_t& id) { return h.run(id); },
                                                       h.options(Superseded::deliver));
  worker.request_stop();
  worker.submit(7);
  CHECK_FALSE(worker.busy());
  CHECK(worker.wait_idle(30s));
  CHECK(h.gate.started_jobs().empty());
}
