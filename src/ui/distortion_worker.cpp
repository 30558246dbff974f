#include "ui/distortion_worker.h"

#include <exception>
#include <utility>

#include "geometry/errors.h"

namespace arapedit::ui {

DistortionWorker::DistortionWorker()
    : worker_([this](Request& request) { return evaluate(request); }, {.superseded = Superseded::deliver, .on_result = {}, .thread_nice = 0}) {}

void DistortionWorker::post(std::shared_ptr<const Mesh> rest, const SolverSettings& settings,
                            std::uint64_t structure_key, Eigen::MatrixX3d positions, std::uint64_t tag) {
  worker_.submit(Request{std::move(rest), settings, structure_key, std::move(positions), tag});
}

DistortionResult DistortionWorker::evaluate(Request& request) {
  DistortionResult result;
  result.tag = request.tag;
  try {
    if (!request.rest) throw InvalidInputError("no mesh");
    if (!solver_ || solver_mesh_ != request.rest || solver_key_ != request.structure_key) {
      solver_.reset();  // free the old cells before building the new ones
      SolverSettings settings = request.settings;
      settings.threads = 1;  // the live solver has the other core
      solver_ = std::make_unique<ArapSolver>(*request.rest, settings);
      solver_mesh_ = request.rest;
      solver_key_ = request.structure_key;
    }
    result.values = solver_->vertex_distortion(request.positions);
  } catch (const std::exception& e) {
    solver_.reset();
    result.values.resize(0);
    result.error = std::string("distortion view: ") + e.what();
  } catch (...) {  // the worker's `run` must not throw
    solver_.reset();
    result.values.resize(0);
    result.error = "distortion view: unknown error";
  }
  return result;
}

}  // namespace arapedit::ui
