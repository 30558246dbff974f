#include "live/live_session.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "geometry/errors.h"
#include "geometry/vertex_normals.h"
#include "live/thread_priority.h"
#include "solver/affine_drag_response.h"
#include "solver/claimed_answer.h"
#include "solver/parallel_for.h"

namespace arapedit {

namespace {

using Seconds = std::chrono::duration<double>;
constexpr std::size_t max_queued_errors = 32;

std::string with_thousands(long long n) {
  std::string digits = std::to_string(n < 0 ? -n : n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return n < 0 ? "-" + out : out;
}

}  // namespace

const char* to_string(LivePhase phase) {
  switch (phase) {
    case LivePhase::empty: return "empty";
    case LivePhase::factorizing: return "factorizing";
    case LivePhase::solving: return "solving";
    case LivePhase::converged: return "converged";
    case LivePhase::capped: return "capped";
    case LivePhase::failed: return "failed";
    case LivePhase::stopped: return "stopped";
  }
  return "unknown";
}

// Everything only the worker thread touches. Nested, so it reaches the session's members.
struct LiveSession::Worker {
  explicit Worker(LiveSession& session) : s(session) {}

  LiveSession& s;

  // The installed structure.
  std::unique_ptr<ArapSolver> solver;
  std::shared_ptr<const Mesh> mesh;
  SolveOptions solve_options;
  std::uint64_t structure_id = 0;

  // The pose and where it is heading.
  Eigen::MatrixX3d positions;
  Eigen::MatrixX3d targets;
  std::uint64_t generation = 0;
  LiveClock::time_point targets_posted_at{};
  bool latency_pending = false;  // no frame reflects the newest targets yet
  bool needs_solve = false;

  // A structural change being factorized, and targets posted for it meanwhile.
  std::optional<StructuralChange> awaited;
  std::uint64_t awaited_id = 0;
  std::uint64_t last_structure_id = 0;
  std::optional<TargetUpdate> held_targets;
  bool refusal_reported = false;  // targets refused since the last structure failed: said once

  // Publishing. Packing a frame (floats and normals: 3 ms on 173k vertices) is on the path from
  // new targets to the screen, and the solver's threads are idle meanwhile: it takes two.
  ParallelFor pack_pool{2};
  std::vector<float> normal_sums;  // the second thread's half of the faces
  std::uint64_t frame_sequence = 0;
  LiveClock::time_point last_publish{};
  bool publish_next = false;  // publish the next iterate whatever the interval
  bool dirty = false;         // an iterate newer than the last published frame exists
  bool first_pose_shown = false;  // this solve's first global step is on screen already
  bool pose_replaced = false;     // `positions` is not the last solve's: fit rotations afresh
  std::optional<double> converged_start;  // `positions` was put back converged, with this energy (NaN: unknown)
  std::vector<double> solve_energies;  // energy after each iteration of the current solve
  int last_iteration = 0;
  double last_energy = 0.0;

  // Drag previews (AffineDragResponse): the response to the dragged rows' affine motion, the
  // rows the last update changed (a drag changes the same ones post after post), and the
  // update previewed ahead of the solve (until the worker takes it, older poses stay off screen).
  AffineDragResponse drag;
  std::vector<int> last_changed_rows;
  double mesh_scale = 1.0;  // bounding-box diagonal: "unchanged" and "affine" are relative to it
  Eigen::MatrixX3d preview_pose;
  std::uint64_t previewed_post = 0;  // TargetUpdate::post_sequence of the newest preview
  bool preview_on_screen = false;

  // iterations/s over a sliding window.
  LiveClock::time_point window_start{};
  int window_iterations = 0;
  double rate = 0.0;
  bool in_run = false;  // solving without a pause since the window started

  void begin_structure(StructuralChange change) {
    const bool superseding = awaited.has_value();
    if (preview_on_screen) {
      // The previewed targets were dropped with the old constrained set: back to the pose
      // solving continues from, so the screen does not keep targets nobody will solve.
      preview_on_screen = false;
      if (mesh && positions.rows() == mesh->V.rows()) publish(positions, last_iteration, last_energy, false);
    }
    awaited_id = ++last_structure_id;
    held_targets.reset();
    needs_solve = false;
    latency_pending = false;
    in_run = false;
    refusal_reported = false;
    {
      // Before submitting: once the helper can start, the HUD already says so.
      std::lock_guard lock(s.stats_mutex_);
      if (superseding) ++s.stats_.structures_discarded;
      s.stats_.phase = LivePhase::factorizing;
      s.stats_.status = "factorizing " + with_thousands(change.mesh->num_vertices()) + " vertices…";
      s.stats_.converged = false;
      s.stats_.iterations_per_second = 0.0;
      s.factorization_started_ = LiveClock::now();
    }
    s.factorizer_.submit({awaited_id, change.mesh, change.settings, change.constrained});
    awaited = std::move(change);
  }

  void accept_targets(TargetUpdate update) {
    if (awaited) {  // meant for the structure being factorized
      held_targets = std::move(update);
      return;
    }
    if (!solver) {
      if (refusal_reported) return;  // one message per failed structure, not one per drag event
      refusal_reported = true;
      throw SolverError("targets (generation " + std::to_string(update.generation) +
                        ") ignored: the last structural change failed; post a new one");
    }
    if (update.targets.rows() != static_cast<Eigen::Index>(solver->constrained_vertices().size())) {
      throw InvalidInputError("targets (generation " + std::to_string(update.generation) +
                              ") have " + std::to_string(update.targets.rows()) +
                              " rows for " +
                              std::to_string(solver->constrained_vertices().size()) +
                              " constrained vertices");
    }
    if (needs_solve) {  // a solve was running for older targets: it restarts from here
      std::lock_guard lock(s.stats_mutex_);
      ++s.stats_.restarts;
    }
    prepare_drag_preview(update.targets);
    const bool already_previewed = update.post_sequence != 0 && update.post_sequence == previewed_post;
    preview_on_screen = false;
    start_from(update.start_pose, update.start_pose_solve);
    set_targets(std::move(update.targets), update.generation, update.posted_at, !already_previewed);
    settle_on_converged_start();
  }

  // A pose the caller asks the next solve to start from (undo's), if it fits the mesh. The last
  // solve's rotations belong to the pose replaced: the next solve fits its own.
  // A claim of convergence holds for its own pose only: any later start (or none) drops it.
  void start_from(const std::shared_ptr<const Eigen::MatrixX3d>& pose, const StartPoseSolve& known) {
    converged_start.reset();
    if (!pose || !mesh || pose->rows() != mesh->V.rows()) return;
    positions = *pose;
    pose_replaced = true;
    if (known.converged) converged_start = known.energy;
  }

  // After set_targets: a pose put back as converged for these targets is the answer, shown as it
  // is. Solving on from it would move it for a stateful energy (see StartPoseSolve), so undo,
  // redo and reopening would not come back to the pose that was seen. Its constrained rows must
  // be the targets (else the claim is about other targets, and the pose is only a start).
  void settle_on_converged_start() {
    if (!converged_start) return;
    const double energy = *converged_start;
    converged_start.reset();
    if (first_unmet_target(positions, solver->constrained_vertices(), targets, mesh_scale) >= 0) return;
    // A stated energy must be the pose's (a session's claim is checked as deform checks it).
    if (std::isfinite(energy) && !claimed_energy_problem(*solver, positions, energy).empty()) return;
    needs_solve = false;
    in_run = false;
    solve_energies.clear();
    last_iteration = 0;
    if (std::isfinite(energy)) last_energy = energy;
    publish(positions, 0, energy, true);
    std::lock_guard lock(s.stats_mutex_);
    s.stats_.converged = true;
    s.stats_.energy = energy;  // NaN when the claim came without one: not the last solve's
    s.stats_.iteration = 0;
    s.stats_.iterations_per_second = 0.0;
    s.stats_.phase = LivePhase::converged;
    s.stats_.status = "converged (the pose put back)";
  }

  // The second update in a row that moves the same constrained rows starts a drag: from then on
  // its updates can be previewed (two back-substitutions, once per drag).
  void prepare_drag_preview(const Eigen::MatrixX3d& next) {
    std::vector<int> changed = AffineDragResponse::changed_rows(targets, next, 1e-9 * mesh_scale);
    if (changed.empty()) return;
    if (changed == last_changed_rows && !(drag.built() && drag.rows() == changed)) {
      drag.build(*solver, changed, next, mesh_scale);
    }
    last_changed_rows = std::move(changed);
  }

  // At a check point of the solve, with `pose` its newest iterate for `targets` (after the first
  // global step: that step's pose, so the preview is exactly the global step for the waiting
  // targets with the same rotations; after an iteration: the iterate, Anderson's extrapolation
  // included): shows the waiting update's preview if it is a motion of the dragged rows.
  // True if it did.
  bool try_preview(const Eigen::MatrixX3d& pose) {
    if (!drag.built()) return false;
    std::optional<TargetUpdate> pending = s.mailbox_.peek_targets(previewed_post);
    // An update that brings its own start pose is not a drag step: extrapolating it from the
    // current pose would show a pose that solve never starts from.
    if (!pending || pending->start_pose) return false;
    if (!drag.predict(pose, targets, pending->targets, preview_pose) || !preview_pose.allFinite()) return false;
    previewed_post = pending->post_sequence;
    publish_frame(preview_pose, pending->generation, 0, std::numeric_limits<double>::quiet_NaN(), false, true,
                  pending->posted_at);
    preview_on_screen = true;
    return true;
  }

  void set_targets(Eigen::MatrixX3d t, std::uint64_t gen, LiveClock::time_point posted,
                   bool track_latency) {
    targets = std::move(t);
    generation = gen;
    targets_posted_at = posted;
    latency_pending = track_latency;
    publish_next = true;
    needs_solve = true;
  }

  void install(BackgroundFactorizer::Result result) {
    if (!awaited || result.id != awaited_id) return;  // stale (the factorizer drops these too)
    StructuralChange change = std::move(*awaited);
    awaited.reset();
    if (!result.solver) {
      held_targets.reset();
      solver.reset();  // it belonged to the previous structure: targets no longer fit it
      needs_solve = false;
      throw SolverError("structural change (" + with_thousands(change.mesh->num_vertices()) +
                        " vertices, " + std::to_string(change.constrained.size()) +
                        " constrained) failed: " + result.error);
    }
    const Mesh& m = *change.mesh;
    drag.reset();
    last_changed_rows.clear();
    preview_on_screen = false;
    mesh_scale = std::max(diagonal_length((m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).transpose()), 1e-300);
    // Continue from the current pose when the vertex set is the same; otherwise from rest.
    const bool same_vertex_set =
        mesh && positions.rows() == m.V.rows() && mesh->F.rows() == m.F.rows() &&
        (mesh == change.mesh || mesh->F == m.F);
    if (!same_vertex_set) positions = m.V;
    solver = std::move(result.solver);
    mesh = change.mesh;
    structure_id = result.id;
    solve_options = change.options;
    solve_options.cancel = nullptr;
    solve_options.on_iteration = nullptr;
    start_from(change.start_pose, change.start_pose_solve);
    if (held_targets) {
      TargetUpdate update = std::move(*held_targets);
      held_targets.reset();
      start_from(update.start_pose, update.start_pose_solve);  // the change's claim is not about these targets
      set_targets(std::move(update.targets), update.generation, update.posted_at, true);
    } else if (change.targets.rows() > 0) {
      set_targets(std::move(change.targets), change.generation, change.posted_at, false);
    } else {
      Eigen::MatrixX3d hold(static_cast<Eigen::Index>(change.constrained.size()), 3);
      for (std::size_t k = 0; k < change.constrained.size(); ++k) {
        hold.row(static_cast<Eigen::Index>(k)) = positions.row(change.constrained[k]);
      }
      set_targets(std::move(hold), change.generation, change.posted_at, false);
    }
    {
      std::lock_guard lock(s.stats_mutex_);
      ++s.stats_.factorizations;
      s.stats_.last_factorization_seconds = result.seconds;
      s.stats_.last_precompute_reused = result.reused_precompute;
      s.stats_.num_vertices = m.num_vertices();
      s.stats_.structure_id = structure_id;
      s.stats_.phase = LivePhase::solving;
      s.stats_.status = "solving";
    }
    settle_on_converged_start();
  }

  void pack(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, LiveFrame& f) {
    if (!s.options_.compute_normals) {
      pack_frame_vertices(X, F, false, f);  // floats only: nothing worth a second thread
      return;
    }
    const Eigen::Index n = X.rows();
    f.vertices.resize(static_cast<std::size_t>(3 * n));
    f.normals.resize(static_cast<std::size_t>(3 * n));
    normal_sums.resize(static_cast<std::size_t>(3 * n));
    const Eigen::Index half = F.rows() / 2;
    pack_pool.run_beside(
        [&] {
          std::fill(f.normals.begin(), f.normals.end(), 0.0f);
          add_face_area_normals(X, F, 0, half, f.normals.data());
        },
        [&] {
          std::fill(normal_sums.begin(), normal_sums.end(), 0.0f);
          add_face_area_normals(X, F, half, F.rows(), normal_sums.data());
        });
    pack_pool.run(static_cast<std::size_t>(n), [&](std::size_t begin, std::size_t end, int) {
      finish_frame_vertices(X, normal_sums.data(), static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(end), f);
    });
  }

  // Publishes an iterate for the current targets, unless a preview of newer ones is on screen.
  void publish(const Eigen::MatrixX3d& X, int iteration, double energy, bool converged) {
    if (preview_on_screen) return;
    publish_frame(X, generation, iteration, energy, converged, false, targets_posted_at);
  }

  void publish_frame(const Eigen::MatrixX3d& X, std::uint64_t frame_generation, int iteration, double energy,
                     bool converged, bool preview, LiveClock::time_point posted_at) {
    if (!X.allFinite()) {
      throw SolverError("the solver produced non-finite positions at iteration " +
                        std::to_string(iteration));
    }
    LiveFrame& f = s.frames_.back();
    f.mesh = mesh;
    f.positions = X;  // reuses the recycled frame's storage when the size matches
    pack(X, mesh->F, f);
    f.structure_id = structure_id;
    f.generation = frame_generation;
    f.sequence = ++frame_sequence;
    f.iteration = iteration;
    f.energy = energy;  // NaN for a first global step's pose (not evaluated yet)
    if (preview) {
      f.energy_history.clear();  // nothing solved toward these targets yet
    } else {
      f.energy_history.assign(solve_energies.begin(), solve_energies.end());  // reuses the frame's storage
    }
    f.converged = converged;
    f.preview = preview;
    const auto now = LiveClock::now();
    f.published_at = now;
    if (s.options_.publish_hook_for_testing) s.options_.publish_hook_for_testing(f);
    s.frames_.publish();
    last_publish = now;
    publish_next = false;
    dirty = false;
    std::lock_guard lock(s.stats_mutex_);
    ++s.stats_.frames_published;
    if (preview) ++s.stats_.previews;
    if (std::isfinite(energy)) s.stats_.energy = energy;
    s.stats_.generation = frame_generation;
    if (preview || latency_pending) {  // the first frame showing these targets
      s.stats_.last_update_latency_seconds = Seconds(now - posted_at).count();
      latency_pending = false;  // a preview shows newer targets than the pending ones
    }
  }

  // New targets reach the screen after the first global step, before its local step: one
  // local step sooner than after the whole iteration. If newer targets are waiting already,
  // this pose is stale: their preview goes up instead.
  void on_first_global_step(const Eigen::MatrixX3d& X) {
    if (try_preview(X)) {
      first_pose_shown = false;
      return;
    }
    first_pose_shown = publish_next;
    if (!publish_next) return;
    solve_energies.clear();
    publish(X, 0, std::numeric_limits<double>::quiet_NaN(), false);
  }

  // Returns false to end the solve: newer mail is waiting.
  bool on_iteration(const IterationReport& report, const IteratePositions& X) {
    if (s.options_.iteration_hook_for_testing) s.options_.iteration_hook_for_testing(report.iteration);
    last_iteration = report.iteration;
    last_energy = report.energy;
    if (report.iteration == 1) solve_energies.clear();
    solve_energies.push_back(report.energy);
    // The first iteration's pose is its global step's (the local step only refits rotations):
    // when that is on screen, only the energy is new.
    dirty = !(report.iteration == 1 && first_pose_shown);
    // Checked here, after the iteration, not through SolveOptions::cancel (which the solver
    // checks before each iteration): every solve then completes at least one iteration, so
    // targets posted faster than a restart costs (setup + one iteration on a big mesh) still
    // make progress instead of restarting forever.
    const bool interrupted = s.mailbox_.interrupt_flag()->load(std::memory_order_acquire);
    if (interrupted && drag.built()) try_preview(X.get());  // built() first: X.get() converts the pose
    const auto now = LiveClock::now();
    if ((interrupted && dirty) || publish_next || (dirty && now - last_publish >= s.options_.publish_interval)) {
      publish(X.get(), report.iteration, report.energy, false);
    }
    ++window_iterations;
    const double window = Seconds(now - window_start).count();
    std::lock_guard lock(s.stats_mutex_);
    ++s.stats_.total_iterations;
    s.stats_.iteration = report.iteration;
    s.stats_.energy = report.energy;
    if (window >= 0.1) {
      rate = window_iterations / window;
      s.stats_.iterations_per_second = rate;
      if (window >= 0.5) {
        window_start = now;
        window_iterations = 0;
      }
    }
    return !interrupted;
  }

  void solve() {
    solve_energies.clear();  // a solve that ends before its first iteration has no history
    SolveOptions options = solve_options;
    options.cancel = s.mailbox_.stop_flag();  // stop: at once, even before iteration 1
    options.on_iteration = [this](const IterationReport& report, const IteratePositions& X) {
      return on_iteration(report, X);
    };
    // Each solve continues from the last one's pose and rotations (see on_first_global_step),
    // unless the pose was replaced since.
    options.continue_rotations = !pose_replaced;
    pose_replaced = false;
    first_pose_shown = false;
    options.on_first_global_step = [this](const Eigen::MatrixX3d& X) { on_first_global_step(X); };
    const auto start = LiveClock::now();
    if (!in_run) {  // waking up or after a factorization: a fresh rate window
      window_start = start;
      window_iterations = 0;
      in_run = true;
    }
    {
      std::lock_guard lock(s.stats_mutex_);
      s.stats_.phase = LivePhase::solving;
      s.stats_.status = "solving";
      s.stats_.converged = false;
    }
    if (s.options_.solve_hook_for_testing) s.options_.solve_hook_for_testing(generation);
    SolveResult result;
    try {
      result = solver->solve(targets, &positions, options);
    } catch (...) {
      std::lock_guard lock(s.stats_mutex_);
      s.stats_.total_solving_seconds += Seconds(LiveClock::now() - start).count();
      throw;
    }
    {
      std::lock_guard lock(s.stats_mutex_);
      s.stats_.total_solving_seconds += Seconds(LiveClock::now() - start).count();
    }
    if (result.positions.rows() == positions.rows()) positions = std::move(result.positions);
    if (result.status == SolveStatus::cancelled) {
      // Newer mail (or stop) interrupted us. Show the last iterate before a possible
      // refactorization, so the pose on screen is the one solving continues from.
      if (dirty) publish(positions, last_iteration, last_energy, false);
      return;  // needs_solve stays set: the loop takes the mail and restarts
    }
    needs_solve = false;
    in_run = false;
    const bool converged =
        result.status == SolveStatus::converged || result.status == SolveStatus::no_free_vertices;
    publish(positions, result.iterations, result.energy, converged);
    std::lock_guard lock(s.stats_mutex_);
    s.stats_.converged = converged;
    s.stats_.iteration = result.iterations;
    s.stats_.iterations_per_second = 0.0;
    s.stats_.phase = converged ? LivePhase::converged : LivePhase::capped;
    const std::string iterations =
        std::to_string(result.iterations) + (result.iterations == 1 ? " iteration" : " iterations");
    s.stats_.status = converged ? "converged after " + iterations : "stopped at the iteration cap (" + iterations + ")";
  }
};

LiveSession::LiveSession(LiveSessionOptions options)
    : options_(std::move(options)),
      factorizer_([this] { mailbox_.wake(); }, options_.factorization_hook_for_testing, options_.solver_thread_nice) {
  stats_.status = "no mesh";
  worker_ = std::jthread([this] { run(); });
}

LiveSession::~LiveSession() {
  stop();
  // factorizer_ is destroyed next and joins its helper (at most one factorization in flight).
}

void LiveSession::post_structure(StructuralChange change) {
  if (!change.mesh) throw InvalidInputError("post_structure: mesh is null");
  const Mesh& m = *change.mesh;
  if (m.V.rows() == 0 || m.F.rows() == 0) {
    throw InvalidInputError("post_structure: the mesh has " + std::to_string(m.V.rows()) +
                            " vertices and " + std::to_string(m.F.rows()) + " triangles");
  }
  std::vector<char> seen(static_cast<std::size_t>(m.V.rows()), 0);
  for (std::size_t k = 0; k < change.constrained.size(); ++k) {
    const int v = change.constrained[k];
    if (v < 0 || v >= m.V.rows()) {
      throw InvalidInputError("post_structure: constrained[" + std::to_string(k) + "] = " +
                              std::to_string(v) + " is outside [0, " +
                              std::to_string(m.V.rows()) + ")");
    }
    if (seen[static_cast<std::size_t>(v)]++) {
      throw InvalidInputError("post_structure: constrained[" + std::to_string(k) + "] = " +
                              std::to_string(v) + " is repeated");
    }
  }
  const auto k = static_cast<Eigen::Index>(change.constrained.size());
  if (change.targets.rows() != 0 && change.targets.rows() != k) {
    throw InvalidInputError("post_structure: targets has " + std::to_string(change.targets.rows()) +
                            " rows for " + std::to_string(k) + " constrained vertices");
  }
  if (!change.targets.allFinite()) {
    throw InvalidInputError("post_structure: targets contain NaN or Inf");
  }
  if (change.start_pose && !change.start_pose->allFinite())
    throw InvalidInputError("post_structure: start pose contains NaN or Inf");
  mailbox_.post_structure(std::move(change));
}

void LiveSession::post_targets(Eigen::MatrixX3d targets, std::uint64_t generation,
                               std::shared_ptr<const Eigen::MatrixX3d> start_pose, StartPoseSolve start_pose_solve) {
  for (Eigen::Index r = 0; r < targets.rows(); ++r) {
    if (!targets.row(r).allFinite()) {
      throw InvalidInputError("post_targets: targets row " + std::to_string(r) +
                              " is not finite (NaN or Inf)");
    }
  }
  if (start_pose && !start_pose->allFinite()) throw InvalidInputError("post_targets: start pose contains NaN or Inf");
  TargetUpdate update;
  update.targets = std::move(targets);
  update.generation = generation;
  update.start_pose = std::move(start_pose);
  update.start_pose_solve = start_pose_solve;
  mailbox_.post_targets(std::move(update));
}

bool LiveSession::try_take_frame(LiveFrame& frame) { return frames_.take(frame); }

LiveStats LiveSession::stats() const {
  LiveStats copy;
  {
    std::lock_guard lock(stats_mutex_);
    copy = stats_;
    if (copy.phase == LivePhase::factorizing) {
      copy.factorizing_for_seconds = Seconds(LiveClock::now() - factorization_started_).count();
    }
  }
  copy.mail = mailbox_.counters();
  return copy;
}

std::optional<std::string> LiveSession::take_error() {
  std::lock_guard lock(errors_mutex_);
  if (errors_.empty()) return std::nullopt;
  std::string message = std::move(errors_.front());
  errors_.pop_front();
  return message;
}

bool LiveSession::wait_until_settled(std::chrono::nanoseconds timeout) {
  return mailbox_.wait_until_settled(timeout);
}

void LiveSession::stop() {
  std::lock_guard lock(stop_mutex_);
  mailbox_.request_stop();
  factorizer_.request_stop();
  if (worker_.joinable()) worker_.join();
  std::lock_guard stats_lock(stats_mutex_);
  stats_.phase = LivePhase::stopped;
  stats_.status = "stopped";
  stats_.iterations_per_second = 0.0;
}

void LiveSession::report_error(const std::string& message) {
  {
    std::lock_guard lock(errors_mutex_);
    if (errors_.size() >= max_queued_errors) errors_.pop_front();
    errors_.push_back(message);
  }
  std::lock_guard lock(stats_mutex_);
  stats_.phase = LivePhase::failed;
  stats_.status = "error: " + message;
  stats_.converged = false;
  stats_.iterations_per_second = 0.0;
}

void LiveSession::run() {
  lower_this_thread_priority(options_.solver_thread_nice);
  // Nothing may escape this function: an exception leaving a thread terminates the process.
  try {
    Worker w(*this);
    for (;;) {
      const auto wait = w.needs_solve ? LiveMailbox::Wait::no
                        : w.awaited   ? LiveMailbox::Wait::while_busy
                                      : LiveMailbox::Wait::settled;
      LiveMailbox::Mail mail = mailbox_.take(wait);
      if (mail.stop) return;
      try {
        if (mail.structure) w.begin_structure(std::move(*mail.structure));
        if (mail.targets) w.accept_targets(std::move(*mail.targets));
        if (w.awaited) {
          if (auto result = factorizer_.take_result()) w.install(std::move(*result));
        }
        if (w.needs_solve) w.solve();
      } catch (const std::exception& e) {
        w.needs_solve = false;
        w.in_run = false;
        report_error(e.what());
      } catch (...) {
        w.needs_solve = false;
        w.in_run = false;
        report_error("unknown exception in the live solve worker");
      }
    }
  } catch (...) {
    // Only reachable if reporting itself failed (out of memory): end the worker quietly;
    // stats keep the last status and stop()/the destructor still join normally.
  }
}

}  // namespace arapedit
