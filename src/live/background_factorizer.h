#pragma once
// Builds ArapSolvers (precompute + factorization) on a helper std::jthread owned by the live
// session, so the session's worker stays responsive while a large mesh factorizes: it keeps
// reporting progress, and stop() returns within one iteration instead of waiting for a
// factorization that cannot be interrupted.
//
// A job on the same mesh (the same shared_ptr) with the same settings as the last one reuses
// that job's precompute (weights, cells, matrix, the mesh's ordering and structure): a new
// handle set then costs only its own factorization.
//
// Latest wins (a LatestWinsWorker that discards superseded results): submit() replaces a queued
// job; a job that is already factorizing runs to the end (it cannot be cancelled) and its
// result is discarded if a newer job was submitted meanwhile. At most one factorization runs at
// a time, so memory and CPU stay bounded however fast structural changes arrive. The destructor
// joins the helper, so it can wait for one factorization in flight.
//
// Thread-safety: submit(), take_result() and request_stop() may be called from any thread;
// `on_result` runs on the helper thread.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "live/latest_wins_worker.h"
#include "solver/arap_solver.h"

namespace arapedit {

class BackgroundFactorizer {
 public:
  struct Job {
    std::uint64_t id = 0;
    std::shared_ptr<const Mesh> mesh;
    SolverSettings settings;
    std::vector<int> constrained;
  };
  struct Result {
    std::uint64_t id = 0;
    std::unique_ptr<ArapSolver> solver;  ///< null when `error` is set
    std::string error;                   ///< what the precompute or factorization threw
    double seconds = 0.0;                ///< precompute + factorization wall time
    bool reused_precompute = false;      ///< only the factorization ran (same mesh and settings)
  };

  /// `on_result` is called on the helper thread after a result is ready for take_result().
  /// `before_job_for_testing` (optional) runs on the helper before each job; it may block.
  /// `thread_nice` lowers the helper's priority (and the solver pools it creates inherit it).
  explicit BackgroundFactorizer(std::function<void()> on_result,
                                std::function<void(std::uint64_t id)> before_job_for_testing = {},
                                int thread_nice = 0);
  // Destroying it stops and joins the helper (waits for a running factorization).
  BackgroundFactorizer(const BackgroundFactorizer&) = delete;
  BackgroundFactorizer& operator=(const BackgroundFactorizer&) = delete;

  /// Queues `job`, replacing a queued one; a running one's result will be discarded.
  void submit(Job job);
  /// The newest finished result, if any (results of superseded jobs are never returned).
  std::optional<Result> take_result();
  /// No further jobs start (a queued one is dropped); a running factorization finishes and its
  /// result is discarded.
  void request_stop();

 private:
  Result factorize(Job& job);

  std::function<void(std::uint64_t)> before_job_;
  // The helper's own: the last job's precompute and what it was made from. The mesh is held
  // weakly, so a mesh the session has let go of is not kept alive for the cache's sake.
  std::weak_ptr<const Mesh> cached_mesh_;
  SolverSettings cached_settings_;
  std::shared_ptr<const ArapSolver::SharedPrecompute> cached_precompute_;
  LatestWinsWorker<Job, Result> worker_;  // last: joined before the cache above goes
};

}  // namespace arapedit
