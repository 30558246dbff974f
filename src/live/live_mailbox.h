#pragma once
// The inbox of the live solve session's worker: the newest target update, the newest structural
// change, a stop request, and a wake-up from the background factorizer. Latest wins: posting
// replaces what the worker has not taken yet, so a burst of 100 target posts costs the worker
// one restart. Posting never waits for the worker (it holds a mutex only to move a value in).
//
// Posting also raises an interrupt flag that the worker checks after every iteration, so a
// running solve ends after its current iteration and restarts with the newest mail.
//
// Thread-safety: every method may be called from any thread concurrently; take() is meant for
// the single worker thread.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "solver/solver_settings.h"

namespace arapedit {

using LiveClock = std::chrono::steady_clock;

/// What the caller knows of a start pose's solve (see TargetUpdate::start_pose).
struct StartPoseSolve {
  /// The pose is the converged answer to the targets it comes with, under the settings in force
  /// (an undone state, a session saved converged): it is shown as it is, without iterating, and
  /// the next targets solve from it. A stateful energy (SR-ARAP's coupled rotations) would not
  /// confirm it in one iteration from the pose alone and would drift on. Trusted only when its
  /// constrained rows are the targets (a structural change without targets holds the
  /// constrained vertices where the pose has them: then the claim is taken as it is).
  bool converged = false;
  double energy = std::numeric_limits<double>::quiet_NaN();  ///< its energy, when known (frames show it)
};

/// New positions for the constrained vertices.
struct TargetUpdate {
  Eigen::MatrixX3d targets;           ///< K×3, one row per constrained vertex, in the order of
                                      ///< StructuralChange::constrained
  std::uint64_t generation = 0;       ///< caller's counter, echoed in the frames that reflect it
  LiveClock::time_point posted_at{};  ///< set by the mailbox
  std::uint64_t post_sequence = 0;    ///< set by the mailbox: 1, 2, 3… per target post
  /// Optional #V×3 pose to solve from instead of the one the session continues from: undo
  /// puts back the pose the user saw (ARAP has several minima, and another start can find
  /// another one). Ignored when its row count is not the mesh's.
  std::shared_ptr<const Eigen::MatrixX3d> start_pose;
  StartPoseSolve start_pose_solve;
};

/// Anything that needs a new factorization: a new mesh, a new constrained set, new settings.
struct StructuralChange {
  std::shared_ptr<const Mesh> mesh;   ///< must be non-null; shared so frames can point at it
  std::vector<int> constrained;       ///< distinct vertex indices; row order of every target
  SolverSettings settings;
  /// Per-solve options (iteration cap, tolerance, Anderson). `cancel` and `on_iteration` are
  /// ignored: the session installs its own.
  SolveOptions options;
  /// K×3 targets to start with, or empty: the constrained vertices stay where they are in the
  /// pose the session continues from.
  Eigen::MatrixX3d targets;
  std::uint64_t generation = 0;       ///< generation of `targets`
  LiveClock::time_point posted_at{};  ///< set by the mailbox
  /// As TargetUpdate::start_pose, for the first solve on the new structure.
  std::shared_ptr<const Eigen::MatrixX3d> start_pose;
  StartPoseSolve start_pose_solve;
};

class LiveMailbox {
 public:
  /// How take() waits when nothing is pending.
  enum class Wait {
    no,          ///< return at once (the worker has iterations to do)
    while_busy,  ///< block, but the worker is not done (e.g. a factorization is running)
    settled,     ///< block, and the worker has nothing left to do: wait_until_settled returns
  };

  struct Mail {
    std::optional<StructuralChange> structure;
    std::optional<TargetUpdate> targets;  ///< posted after `structure` when both are present
    bool stop = false;
  };

  struct Counters {
    std::uint64_t target_posts = 0;
    std::uint64_t targets_superseded = 0;     ///< replaced before the worker took them
    std::uint64_t structure_posts = 0;
    std::uint64_t structures_superseded = 0;  ///< replaced before the worker took them
    std::uint64_t targets_dropped_by_structure = 0;  ///< pending targets a structure made stale
  };

  LiveMailbox() = default;
  LiveMailbox(const LiveMailbox&) = delete;
  LiveMailbox& operator=(const LiveMailbox&) = delete;

  /// Replaces any pending target update. The rows must match the constrained count of the
  /// newest structure posted so far. Never blocks on the worker.
  /// \throw InvalidInputError before any structure was posted, or for a wrong row count.
  void post_targets(TargetUpdate update);

  /// Replaces any pending structural change and drops a pending target update (it was meant
  /// for the previous constrained set). Never blocks on the worker.
  void post_structure(StructuralChange change);

  /// Wakes the worker without mail (the factorizer has a result). Never blocks.
  void wake();

  /// Makes every later take() return stop = true and interrupts a running solve.
  void request_stop();

  /// Takes all pending mail (and clears the interrupt flag unless stopping). Blocks according
  /// to `wait` while nothing is pending and no wake-up or stop came. Worker thread.
  Mail take(Wait wait);

  /// A copy of the pending target update if one is pending, was posted after post number
  /// `newer_than`, and no structural change or stop is pending (which would make it stale):
  /// the worker previews it mid-solve, and takes it later.
  [[nodiscard]] std::optional<TargetUpdate> peek_targets(std::uint64_t newer_than) const;

  /// Blocks until the worker waits in take(Wait::settled) with nothing pending (it has
  /// converged, hit the iteration cap, or failed, for the newest mail), or until stop.
  /// Returns false on timeout or stop. For tests, benchmarks and batch tools.
  bool wait_until_settled(std::chrono::nanoseconds timeout);

  /// Set while mail is pending or a stop was requested: the worker ends its solve after the
  /// current iteration.
  [[nodiscard]] const std::atomic<bool>* interrupt_flag() const { return &interrupt_; }
  /// Set once stop was requested: the solve's cancel flag (checked even before iteration 1).
  [[nodiscard]] const std::atomic<bool>* stop_flag() const { return &stop_flag_; }

  [[nodiscard]] Counters counters() const;

 private:
  [[nodiscard]] bool has_mail_locked() const;

  mutable std::mutex mutex_;
  std::condition_variable mail_cv_;     // the worker waits here
  std::condition_variable settled_cv_;  // wait_until_settled waits here
  std::optional<StructuralChange> structure_;
  std::optional<TargetUpdate> targets_;
  std::optional<std::size_t> latest_constrained_count_;
  bool woken_ = false;
  bool stop_ = false;
  bool settled_ = false;
  Counters counters_;
  std::atomic<bool> interrupt_{false};
  std::atomic<bool> stop_flag_{false};
};

}  // namespace arapedit
