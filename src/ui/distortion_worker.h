#pragma once
// DistortionWorker: computes the distortion view's per-vertex values
// (ArapSolver::vertex_distortion) on its own thread, so the editor's UI thread never waits for
// a precompute (cells, weights: ~O(E), hundreds of ms on 173k vertices) or an O(E) evaluation.
// Latest wins: a post replaces a pending request; the thread sleeps when there is none. The
// solver's cells are rebuilt only when `structure_key` changes (new rest mesh or settings).
// Inputs: rest mesh (#V×3, #F×3), settings as for ArapSolver, positions #V×3.
// Errors (invalid input, size mismatch) never escape the thread: take_error() returns them.
// Thread-safety: post, try_take, take_error, wait_idle from any one thread (the UI thread);
// the destructor stops and joins the thread (waits for an evaluation in progress).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "solver/solver_settings.h"

namespace arapedit::ui {

struct DistortionResult {
  Eigen::VectorXd values;   ///< #V, ≥ 0 (0 = rigid)
  std::uint64_t tag = 0;    ///< the tag of the request it answers
};

class DistortionWorker {
 public:
  DistortionWorker();
  ~DistortionWorker();
  DistortionWorker(const DistortionWorker&) = delete;
  DistortionWorker& operator=(const DistortionWorker&) = delete;

  /// Asks for the distortion of `positions` on `rest` with `settings`; replaces a pending
  /// request. `tag` comes back with the result (e.g. the frame it was taken from).
  void post(std::shared_ptr<const Mesh> rest, const SolverSettings& settings, std::uint64_t structure_key,
            Eigen::MatrixX3d positions, std::uint64_t tag);
  /// Moves the newest finished result into `out`; false when there is none new.
  bool try_take(DistortionResult& out);
  /// True while a request is pending or being evaluated.
  [[nodiscard]] bool busy() const;
  std::optional<std::string> take_error();
  /// Blocks until no request is pending or running, or `timeout`; false on timeout (tests).
  bool wait_idle(std::chrono::milliseconds timeout);

 private:
  struct Request {
    std::shared_ptr<const Mesh> rest;
    SolverSettings settings;
    std::uint64_t structure_key = 0;
    Eigen::MatrixX3d positions;
    std::uint64_t tag = 0;
  };
  void run(std::stop_token stop);

  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable idle_;
  std::optional<Request> pending_;
  bool running_ = false;
  std::optional<DistortionResult> result_;
  std::optional<std::string> error_;
  std::jthread thread_;  // last: joined before the state above is destroyed
};

}  // namespace arapedit::ui
