#include "ui/distortion_worker.h"

#include "geometry/errors.h"
#include "solver/arap_solver.h"

namespace arapedit::ui {

DistortionWorker::DistortionWorker() : thread_([this](std::stop_token stop) { run(stop); }) {}

DistortionWorker::~DistortionWorker() {
  thread_.request_stop();
  wake_.notify_all();
}

void DistortionWorker::post(std::shared_ptr<const Mesh> rest, const SolverSettings& settings,
                            std::uint64_t structure_key, Eigen::MatrixX3d positions, std::uint64_t tag) {
  {
    std::lock_guard lock(mutex_);
    pending_ = Request{std::move(rest), settings, structure_key, std::move(positions), tag};
  }
  wake_.notify_one();
}

bool DistortionWorker::try_take(DistortionResult& out) {
  std::lock_guard lock(mutex_);
  if (!result_) return false;
  out = std::move(*result_);
  result_.reset();
  return true;
}

bool DistortionWorker::busy() const {
  std::lock_guard lock(mutex_);
  return pending_.has_value() || running_;
}

std::optional<std::string> DistortionWorker::take_error() {
  std::lock_guard lock(mutex_);
  std::optional<std::string> e = std::move(error_);
  error_.reset();
  return e;
}

bool DistortionWorker::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, timeout, [&] { return !pending_ && !running_; });
}

void DistortionWorker::run(std::stop_token stop) {
  std::unique_ptr<ArapSolver> solver;
  std::shared_ptr<const Mesh> solver_mesh;
  std::uint64_t solver_key = 0;
  for (;;) {
    Request request;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, stop, [&] { return pending_.has_value(); });
      if (stop.stop_requested()) return;
      request = std::move(*pending_);
      pending_.reset();
      running_ = true;
    }
    DistortionResult result;
    result.tag = request.tag;
    std::optional<std::string> error;
    try {
      if (!request.rest) throw InvalidInputError("distortion view: no mesh");
      if (!solver || solver_mesh != request.rest || solver_key != request.structure_key) {
        solver.reset();  // free the old cells before building the new ones
        SolverSettings settings = request.settings;
        settings.threads = 1;  // the live solver has the other core
        solver = std::make_unique<ArapSolver>(*request.rest, settings);
        solver_mesh = request.rest;
        solver_key = request.structure_key;
      }
      result.values = solver->vertex_distortion(request.positions);
    } catch (const std::exception& e) {
      solver.reset();
      error = std::string("distortion view: ") + e.what();
    }
    {
      std::lock_guard lock(mutex_);
      running_ = false;
      if (error) {
        error_ = std::move(error);
      } else {
        result_ = std::move(result);
      }
    }
    idle_.notify_all();
  }
}

}  // namespace arapedit::ui
