#include "live/background_factorizer.h"

#include "live/thread_priority.h"

#include <exception>
#include <utility>

namespace arapedit {

BackgroundFactorizer::BackgroundFactorizer(std::function<void()> on_result,
                                           std::function<void(std::uint64_t)> before_job_for_testing,
                                           int thread_nice)
    : on_result_(std::move(on_result)),
      before_job_(std::move(before_job_for_testing)),
      thread_nice_(thread_nice),
      thread_([this](std::stop_token stop) { run(std::move(stop)); }) {}

BackgroundFactorizer::~BackgroundFactorizer() {
  request_stop();
  if (thread_.joinable()) thread_.join();
}

void BackgroundFactorizer::submit(Job job) {
  {
    std::lock_guard lock(mutex_);
    latest_id_ = job.id;
    queued_ = std::move(job);
    result_.reset();  // an older finished result is stale now
  }
  cv_.notify_one();
}

std::optional<BackgroundFactorizer::Result> BackgroundFactorizer::take_result() {
  std::lock_guard lock(mutex_);
  return std::exchange(result_, std::nullopt);
}

void BackgroundFactorizer::request_stop() {
  thread_.request_stop();  // condition_variable_any::wait with the token wakes on this
  cv_.notify_all();
}

void BackgroundFactorizer::run(std::stop_token stop) {
  lower_this_thread_priority(thread_nice_);
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      // wait() returns the predicate even when woken by the stop, so a queued job would
      // still start: a stop must be checked on its own.
      cv_.wait(lock, stop, [this] { return queued_.has_value(); });
      if (stop.stop_requested()) return;
      job = std::move(*queued_);
      queued_.reset();
    }
    Result result;
    result.id = job.id;
    const auto start = std::chrono::steady_clock::now();
    try {
      if (before_job_) before_job_(job.id);
      std::unique_ptr<ArapSolver> solver;
      if (cached_precompute_ && cached_mesh_.lock() == job.mesh && cached_settings_ == job.settings) {
        solver = std::make_unique<ArapSolver>(cached_precompute_);
        result.reused_precompute = true;
      } else {
        cached_precompute_.reset();  // free the old mesh's data before building the new
        solver = std::make_unique<ArapSolver>(*job.mesh, job.settings);
        cached_precompute_ = solver->shared_precompute();
        cached_mesh_ = job.mesh;
        cached_settings_ = job.settings;
      }
      solver->set_constrained_vertices(job.constrained);
      result.solver = std::move(solver);
    } catch (const std::exception& e) {
      result.error = e.what();
    } catch (...) {
      result.error = "unknown exception during the precompute";
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    job = Job{};  // release our reference to the mesh before publishing
    bool publish = false;
    {
      std::lock_guard lock(mutex_);
      if (!stop.stop_requested() && result.id == latest_id_) {
        result_ = std::move(result);
        publish = true;
      }
    }
    // A discarded result is destroyed here, on the helper, so freeing a large factor never
    // stalls the worker.
    if (publish && on_result_) on_result_();
  }
}

}  // namespace arapedit
