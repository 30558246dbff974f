#pragma once
// The live solve session: while the user drags handles, a worker thread keeps iterating the
// ARAP solver toward the newest targets and publishes every few milliseconds a complete pose
// that the renderer takes without ever waiting for the solver.
//
//   UI thread ── post_targets / post_structure ──▶ LiveMailbox (latest wins) ──▶ worker
//   worker ── ArapSolver::solve, one iteration at a time ──▶ TripleBuffer<LiveFrame> ──▶ renderer
//   worker ── structural change ──▶ BackgroundFactorizer (helper thread) ──▶ worker
//
// - A new target update ends the running solve after its current iteration (every solve
//   completes at least one, so posting faster than an iteration still makes progress); the
//   solve restarts from the current pose and rotations with the newest targets (a burst = one
//   restart), and its first global step is on screen before that iteration's local step runs.
// - While a handle is dragged (the same constrained rows moved as one affine body, post after
//   post), targets reach the screen sooner still: at the solve's next check point (after a
//   global step, after an iteration) the worker shows its newest iterate plus the global step's
//   linear response to the waiting targets (AffineDragResponse, built on the drag's second
//   post: two back-substitutions), then restarts for them as above. Until it has taken them,
//   iterates for older targets stay off screen.
// - A structural change (mesh, constrained set, settings) is factorized on a helper thread (a
//   new constrained set on the same mesh and settings reuses the mesh's precompute);
//   meanwhile the last frame stays visible and stats().status says "factorizing 173,000
//   vertices…". When ready, solving continues from the current pose when the new mesh has the
//   same vertices and triangles, else from the new mesh's rest pose. A newer change supersedes
//   one being factorized (the running factorization completes and is discarded; it cannot be
//   interrupted).
// - When a solve converges (or reaches its iteration cap, or fails), the worker sleeps on a
//   condition variable until the next post: no polling, 0% CPU at rest.
// - Exceptions on the worker or the helper are caught and queued for take_error(); the worker
//   keeps running and the process never terminates because of them.
// - Frames hold a shared_ptr to their mesh, so up to four meshes (three slots and the
//   renderer's frame) can stay alive briefly after a new mesh is posted.
// - stop() returns within one solver iteration, even mid-factorization; the destructor also
//   joins the helper, which may take the rest of a running factorization.
//
// Thread-safety: post_*, stats, take_error, wait_until_settled, stop may be called from any
// thread; try_take_frame from one consumer (render) thread at a time. No GL here.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "live/background_factorizer.h"
#include "live/live_frame.h"
#include "live/live_mailbox.h"
#include "live/triple_buffer.h"

namespace arapedit {

/// What the worker is doing.
enum class LivePhase {
  empty,        ///< no structure posted yet
  factorizing,  ///< a structural change is being precomputed/factorized
  solving,      ///< iterating toward the newest targets
  converged,    ///< the newest targets are reached (relative tolerance); sleeping
  capped,       ///< the iteration cap was reached before convergence; sleeping
  failed,       ///< the last structural change or solve failed (see take_error); sleeping
  stopped,      ///< stop() was called
};
const char* to_string(LivePhase phase);

/// Figures for the HUD. Times in seconds.
struct LiveStats {
  LivePhase phase = LivePhase::empty;
  std::string status;               ///< e.g. "factorizing 173,000 vertices…", "converged"
  int num_vertices = 0;             ///< of the installed structure
  double iterations_per_second = 0; ///< over the last ~0.5 s of solving; 0 when asleep
  double last_factorization_seconds = 0;  ///< precompute + factorization of the installed one
  bool last_precompute_reused = false;    ///< the mesh's precompute was reused: factorization only
  double factorizing_for_seconds = 0;     ///< time since the running factorization started
  double last_update_latency_seconds = 0; ///< target post → first published frame reflecting it
  /// Of the newest iterate. Frames of a first global step carry none yet (NaN); this one is
  /// the newest evaluated, for HUDs.
  double energy = 0;
  bool converged = false;           ///< the newest targets are converged
  int iteration = 0;                ///< of the current solve
  std::uint64_t generation = 0;     ///< targets generation of the newest published frame
  std::uint64_t structure_id = 0;   ///< of the installed structure (0 = none)
  std::uint64_t total_iterations = 0;
  double total_solving_seconds = 0; ///< wall time spent inside solves
  std::uint64_t restarts = 0;       ///< solves cancelled by newer targets and restarted
  std::uint64_t frames_published = 0;
  std::uint64_t previews = 0;       ///< of those, drag previews (LiveFrame::preview)
  std::uint64_t factorizations = 0;            ///< installed structures
  std::uint64_t structures_discarded = 0;      ///< superseded before they could be installed
  LiveMailbox::Counters mail;       ///< posts and latest-wins supersessions
};

struct LiveSessionOptions {
  /// Minimum time between two published frames while iterating (the first frame for new
  /// targets and the final frame of a solve are always published): keeps small meshes, with
  /// thousands of iterations per second, from spending their time converting frames.
  std::chrono::microseconds publish_interval{4000};
  bool compute_normals = true;  ///< fill LiveFrame::normals on the worker
  /// Nice increment for the worker, the factorizer and the solver's pool threads (see
  /// thread_priority.h). The editor lowers them so its frames never wait for an iteration.
  int solver_thread_nice = 0;
  /// Test hook: runs on the worker after every iteration (may throw or block).
  std::function<void(int iteration)> iteration_hook_for_testing;
  /// Test hook: runs on the worker as each solve starts, with its targets' generation (may
  /// post, throw or block).
  std::function<void(std::uint64_t generation)> solve_hook_for_testing;
  /// Test hook: runs on the worker with every frame just before it is published.
  std::function<void(const LiveFrame& frame)> publish_hook_for_testing;
  /// Test hook: runs on the factorizer's helper thread before each precompute (may throw or
  /// block, standing in for a long factorization).
  std::function<void(std::uint64_t structure)> factorization_hook_for_testing;
};

class LiveSession {
 public:
  /// Starts the worker and the factorizer threads (both idle until the first post).
  /// Thread-safety: construct and destroy from one thread.
  explicit LiveSession(LiveSessionOptions options = {});
  /// stop(), then joins the factorizer (waits for a factorization in flight, which cannot be
  /// interrupted). Never throws.
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  /// Posts a structural change; the worker re-factorizes in the background. Supersedes any
  /// pending or factorizing change and drops pending target updates. Never blocks on the worker.
  /// \throw InvalidInputError for a null or empty mesh, constrained indices out of range or
  ///        repeated, or targets that are neither empty nor K×3 finite (K = #constrained).
  /// Thread-safe.
  void post_structure(StructuralChange change);

  /// Posts new targets (K×3, K of the newest posted structure). Latest wins; never blocks on
  /// the worker. `start_pose` (optional, #V×3): solve from it rather than from the current pose
  /// (see TargetUpdate), with what is known of its solve (`start_pose_solve`).
  /// \throw InvalidInputError before any structure, for a wrong row count, or for non-finite
  /// values. Thread-safe.
  void post_targets(Eigen::MatrixX3d targets, std::uint64_t generation,
                    std::shared_ptr<const Eigen::MatrixX3d> start_pose = nullptr,
                    StartPoseSolve start_pose_solve = {});

  /// If a frame newer than the last one taken exists, swaps it into `frame` (the previous
  /// contents of `frame` are recycled) and returns true. Never blocks. One consumer thread.
  bool try_take_frame(LiveFrame& frame);

  /// A snapshot of the statistics. Never waits on the solver (a tiny mutex). Thread-safe.
  [[nodiscard]] LiveStats stats() const;

  /// The oldest error message not yet taken (worker or factorizer exceptions), if any.
  /// Thread-safe.
  std::optional<std::string> take_error();

  /// Blocks until the worker has nothing left to do for the newest posts (converged, capped or
  /// failed), or `timeout`. Returns false on timeout. For tests, benchmarks, batch tools.
  /// Thread-safe.
  bool wait_until_settled(std::chrono::nanoseconds timeout);

  /// Stops the worker: returns within one solver iteration, also mid-factorization (the
  /// factorization finishes on the helper, result discarded, joined by the destructor).
  /// Later posts are ignored. Idempotent. Thread-safe (but not concurrently with destruction,
  /// and never from the worker itself, i.e. from a test hook).
  void stop();

 private:
  struct Worker;
  void run();
  void report_error(const std::string& message);

  LiveSessionOptions options_;
  LiveMailbox mailbox_;
  TripleBuffer<LiveFrame> frames_;
  mutable std::mutex stats_mutex_;
  LiveStats stats_;
  std::chrono::steady_clock::time_point factorization_started_{};
  std::mutex errors_mutex_;
  std::deque<std::string> errors_;
  std::mutex stop_mutex_;
  // Declared after the mailbox (it wakes the mailbox) and before the worker (the worker uses
  // it), so destruction joins the worker first, then the factorizer.
  BackgroundFactorizer factorizer_;
  std::jthread worker_;
};

}  // namespace arapedit
