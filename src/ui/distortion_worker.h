#pragma once
// DistortionWorker: computes the distortion view's per-vertex values
// (ArapSolver::vertex_distortion) on its own thread, so the editor's UI thread never waits for
// a precompute (cells, weights: ~O(E), hundreds of ms on 173k vertices) or an O(E) evaluation.
// Latest wins (a LatestWinsWorker that delivers superseded results: an older pose's map is worth
// showing until the newer one is ready; the tag tells them apart): a post replaces a pending
// request; the thread sleeps when there is none. The solver's cells are rebuilt only when
// `structure_key` changes (new rest mesh or settings).
// Inputs: rest mesh (#V×3, #F×3), settings as for ArapSolver, positions #V×3.
// Errors (invalid input, size mismatch) never escape the thread: the result carries them.
// Thread-safety: post, take, busy, wait_idle from any one thread (the UI thread); the
// destructor stops and joins the thread (waits for an evaluation in progress).
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "live/latest_wins_worker.h"
#include "solver/arap_solver.h"
#include "solver/solver_settings.h"

namespace arapedit::ui {

struct DistortionResult {
  Eigen::VectorXd values;   ///< #V, ≥ 0 (0 = rigid); empty when `error` is set
  std::uint64_t tag = 0;    ///< the tag of the request it answers
  std::string error;        ///< why the evaluation failed ("distortion view: …"), else empty
};

class DistortionWorker {
 public:
  DistortionWorker();
  DistortionWorker(const DistortionWorker&) = delete;
  DistortionWorker& operator=(const DistortionWorker&) = delete;

  /// Asks for the distortion of `positions` on `rest` with `settings`; replaces a pending
  /// request. `tag` comes back with the result (e.g. the frame it was taken from).
  void post(std::shared_ptr<const Mesh> rest, const SolverSettings& settings, std::uint64_t structure_key,
            Eigen::MatrixX3d positions, std::uint64_t tag);
  /// The newest finished evaluation (values or an error), once; nullopt when there is none new.
  std::optional<DistortionResult> take() { return worker_.take(); }
  /// True while a request is pending or being evaluated.
  [[nodiscard]] bool busy() const { return worker_.busy(); }
  /// Blocks until no request is pending or running, or `timeout`; false on timeout (tests).
  bool wait_idle(std::chrono::milliseconds timeout) { return worker_.wait_idle(timeout); }

 private:
  struct Request {
    std::shared_ptr<const Mesh> rest;
    SolverSettings settings;
    std::uint64_t structure_key = 0;
    Eigen::MatrixX3d positions;
    std::uint64_t tag = 0;
  };
  DistortionResult evaluate(Request& request);

  // The helper's own: the solver whose cells the last requests used.
  std::unique_ptr<ArapSolver> solver_;
  std::shared_ptr<const Mesh> solver_mesh_;
  std::uint64_t solver_key_ = 0;
  LatestWinsWorker<Request, DistortionResult> worker_;  // last: joined before the solver goes
};

}  // namespace arapedit::ui
