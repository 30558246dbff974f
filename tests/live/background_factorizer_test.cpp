// The factorizer on its latest-wins helper (LatestWinsWorker, tested on its own): what runs,
// what is published, what a stop drops, and the precompute reused for the same mesh.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>
#include <vector>

#include "job_gate.h"
#include "live/background_factorizer.h"
#include "live_test_support.h"

namespace {

using arapedit::BackgroundFactorizer;

// A factorizer whose helper holds each job at the gate until released, counting publications.
// The factorizer is optional so a test can destroy it (join its helper) and then inspect.
struct GatedFactorizer {
  arapedit::test::BarCase bar = arapedit::test::make_bar_case(8, 2, 4.0);
  arapedit::test::JobGate gate;
  std::atomic<int> published{0};
  std::optional<BackgroundFactorizer> factorizer;

  GatedFactorizer() {
    factorizer.emplace([this] { ++published; }, [this](std::uint64_t id) { gate.enter(id); });
  }
  void submit(std::uint64_t id) {
    BackgroundFactorizer::Job job;
    job.id = id;
    job.mesh = bar.mesh;
    job.settings.threads = 1;
    job.constrained = bar.constrained;
    factorizer->submit(std::move(job));
  }
};

}  // namespace

TEST_CASE("BackgroundFactorizer: a job queued behind a running one is dropped by a stop, not run") {
  GatedFactorizer f;
  f.submit(1);
  f.gate.wait_started(1);
  f.submit(2);  // queued while job 1 runs
  f.factorizer->request_stop();
  f.gate.release();
  f.factorizer.reset();  // joins: job 1 finishes, job 2 must not start
  CHECK(f.gate.started_jobs() == std::vector<std::uint64_t>{1});
  CHECK(f.published == 0);  // job 1 was stopped and superseded: its result is discarded
}

TEST_CASE("BackgroundFactorizer: latest wins; a superseded result is never published") {
  GatedFactorizer f;
  f.submit(1);
  f.gate.wait_started(1);
  f.submit(2);
  f.submit(3);  // replaces 2 in the queue
  f.gate.release();
  f.gate.wait_started(2);
  std::optional<BackgroundFactorizer::Result> result;
  for (int i = 0; i < 30000 && !result; ++i) {
    result = f.factorizer->take_result();
    if (!result) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(result);
  CHECK(result->id == 3);
  CHECK(result->error.empty());
  REQUIRE(result->solver);
  CHECK(result->reused_precompute);  // same mesh and settings as job 1: only the factorization ran
  f.factorizer.reset();
  CHECK(f.gate.started_jobs() == std::vector<std::uint64_t>{1, 3});
  CHECK(f.published == 1);
}
