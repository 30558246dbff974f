#include "live/background_factorizer.h"

#include <chrono>
#include <exception>
#include <utility>

namespace arapedit {

BackgroundFactorizer::BackgroundFactorizer(std::function<void()> on_result,
                                           std::function<void(std::uint64_t)> before_job_for_testing,
                                           int thread_nice)
    : before_job_(std::move(before_job_for_testing)),
      worker_([this](Job& job) { return factorize(job); },
              {.superseded = Superseded::discard, .on_result = std::move(on_result), .thread_nice = thread_nice}) {}

void BackgroundFactorizer::submit(Job job) { worker_.submit(std::move(job)); }

std::optional<BackgroundFactorizer::Result> BackgroundFactorizer::take_result() { return worker_.take(); }

void BackgroundFactorizer::request_stop() { worker_.request_stop(); }

BackgroundFactorizer::Result BackgroundFactorizer::factorize(Job& job) {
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
  return result;
}

}  // namespace arapedit
