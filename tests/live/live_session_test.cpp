// LiveSession: equality with the synchronous solver, latest wins, structural changes during a
// factorization, prompt stop, untorn frames, and worker exceptions reaching the UI. Threads are
// synchronised through test hooks (latches), never through sleeps; durations are printed and
// only bounded generously for hang detection.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <latch>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "geometry/errors.h"
#include "live/live_session.h"
#include "live/thread_priority.h"
#include "live_test_support.h"

using namespace arapedit;
using namespace arapedit::test;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Posts the bar bent by SR-ARAP (targets 40°, lift 1) and waits for its converged frame.
StructuralChange post_sr_arap_bar(LiveSession& session, const BarCase& bar, const SolveOptions& options,
                                  LiveFrame& frame) {
  StructuralChange first = bar_structure(bar, bar_targets(bar, 40.0, 1.0), 1, options);
  first.settings.energy = EnergyVariant::sr_arap;
  session.post_structure(first);
  REQUIRE(session.wait_until_settled(hang_timeout));
  REQUIRE(drain_frames(session, frame));
  REQUIRE(frame.converged);
  return first;
}

}  // namespace

TEST_CASE("live session: the converged pose equals the synchronous solve") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  const Eigen::MatrixX3d T = bar_targets(bar, 60.0, 2.0);
  const Eigen::MatrixX3d reference =
      synchronous_solve(*bar.mesh, bar.constrained, T, {}, tight_options());

  SUBCASE("targets arriving with the structure") {
    LiveSession session;
    session.post_structure(bar_structure(bar, T, 5));
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());
    LiveFrame frame;
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.converged);
    CHECK(frame.generation == 5);
    CHECK(frame.mesh == bar.mesh);
    const double diff = relative_difference(frame.positions, reference);
    MESSAGE("relative difference to the synchronous solve: " << diff);
    CHECK(diff <= 1e-9);
    const LiveStats s = session.stats();
    CHECK(s.phase == LivePhase::converged);
    CHECK(s.converged);
    CHECK(s.factorizations == 1);
    CHECK(s.num_vertices == bar.mesh->num_vertices());
    CHECK(s.energy == doctest::Approx(frame.energy));
    // The frame carries the whole solve's energy curve: one value per iteration, ending at
    // the frame's energy, never increasing.
    REQUIRE(frame.iteration > 0);
    REQUIRE(frame.energy_history.size() == static_cast<std::size_t>(frame.iteration));
    CHECK(frame.energy_history.back() == frame.energy);
    for (std::size_t k = 1; k < frame.energy_history.size(); ++k)
      CHECK(frame.energy_history[k] <= frame.energy_history[k - 1]);
  }

  SUBCASE("targets posted after the structure settled at rest") {
    LiveSession session;
    session.post_structure(bar_structure(bar, {}));  // hold the handles where they are
    REQUIRE(session.wait_until_settled(hang_timeout));
    session.post_targets(T, 9);
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());
    LiveFrame frame;
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.converged);
    CHECK(frame.generation == 9);
    const double diff = relative_difference(frame.positions, reference);
    MESSAGE("relative difference to the synchronous solve: " << diff);
    // Another path to the minimum: the session's first global step keeps the rotations of the
    // settled pose (SolveOptions::continue_rotations), the synchronous solve refits them first.
    CHECK(diff <= warm_start_agreement);
    // The float array is the same pose, ready for upload.
    for (Eigen::Index i = 0; i < frame.positions.rows(); ++i) {
      for (int c = 0; c < 3; ++c) {
        CHECK(frame.vertices[static_cast<std::size_t>(3 * i + c)] ==
              static_cast<float>(frame.positions(i, c)));
      }
    }
    CHECK(session.stats().last_update_latency_seconds > 0.0);
  }
}

TEST_CASE("live session: new targets reach a frame after the first global step, before its local step") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  std::atomic<bool> armed{false};
  std::latch entered(1), release(1);
  LiveSessionOptions options;
  options.iteration_hook_for_testing = [&](int iteration) {
    if (iteration == 1 && armed.exchange(false)) {  // hold the worker at the end of iteration 1
      entered.count_down();
      release.wait();
    }
  };
  LiveSession session(options);
  session.post_structure(bar_structure(bar, {}));
  REQUIRE(session.wait_until_settled(hang_timeout));
  LiveFrame frame;
  drain_frames(session, frame);

  armed = true;
  session.post_targets(bar_targets(bar, 30.0, 1.0), 1);
  entered.wait();  // iteration 1's local step has run; on_iteration has not published yet
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.generation == 1);
  CHECK(frame.iteration == 0);
  CHECK(std::isnan(frame.energy));  // not evaluated yet
  CHECK(frame.energy_history.empty());
  const Eigen::MatrixX3d first_pose = frame.positions;
  CHECK(relative_difference(first_pose, bar.mesh->V) > 1e-3);  // it moved toward the targets
  release.count_down();
  REQUIRE(session.wait_until_settled(hang_timeout));
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.converged);
  CHECK(std::isfinite(frame.energy));
  CHECK(std::isfinite(session.stats().energy));
}

TEST_CASE("live session: a drag's next targets are previewed from the linear response, never behind") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  struct Seen {
    std::uint64_t generation;
    bool preview;
    int iteration;
    double energy;
    Eigen::MatrixX3d positions;
  };
  std::vector<Seen> seen;  // written by the worker; read here while it is held or settled
  // Holds the worker once at the end of iteration 1, on each arming.
  std::atomic<bool> armed{false};
  std::unique_ptr<std::latch> entered, release;
  LiveSessionOptions options;
  options.iteration_hook_for_testing = [&](int iteration) {
    if (iteration == 1 && armed.exchange(false)) {
      entered->count_down();
      release->wait();
    }
  };
  std::atomic<bool> restructure_on_preview{false};
  LiveSession* session_ptr = nullptr;
  options.publish_hook_for_testing = [&](const LiveFrame& f) {
    seen.push_back({f.generation, f.preview, f.iteration, f.energy, f.positions});
    // A new constrained set right after a preview: the mailbox drops the previewed targets.
    if (f.preview && restructure_on_preview.exchange(false)) {
      StructuralChange change = bar_structure(bar, {});
      change.constrained.pop_back();
      session_ptr->post_structure(std::move(change));
    }
  };
  LiveSession session(options);
  session_ptr = &session;
  // Posts `first` and holds the worker inside its solve; posts `waiting`; lets it go; returns
  // the index of the first frame published after the hold.
  auto post_while_held = [&](const Eigen::MatrixX3d& first, std::uint64_t g, const Eigen::MatrixX3d& waiting) {
    entered = std::make_unique<std::latch>(1);
    release = std::make_unique<std::latch>(1);
    armed = true;
    session.post_targets(first, g);
    entered->wait();  // iteration 1 toward `first` has run
    session.post_targets(waiting, g + 1);
    const std::size_t index = seen.size();
    release->count_down();
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());
    return index;
  };
  session.post_structure(bar_structure(bar, {}));
  REQUIRE(session.wait_until_settled(hang_timeout));
  // Two updates moving the same rows (the handle) make a drag: the second builds the response.
  session.post_targets(bar_targets(bar, 10.0, 0.2), 1);
  REQUIRE(session.wait_until_settled(hang_timeout));
  session.post_targets(bar_targets(bar, 20.0, 0.4), 2);
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK(session.stats().previews == 0);  // nothing was waiting at any check point

  const Eigen::MatrixX3d t4 = bar_targets(bar, 40.0, 0.8);
  const std::size_t after = post_while_held(bar_targets(bar, 30.0, 0.6), 3, t4);
  CHECK(session.stats().previews == 1);
  REQUIRE(seen.size() > after + 1);
  const Seen& preview = seen[after];  // the first frame after the hold: generation 4's preview
  CHECK(preview.generation == 4);
  CHECK(preview.preview);
  CHECK(preview.iteration == 0);
  CHECK(std::isnan(preview.energy));
  for (std::size_t k = 0; k < bar.constrained.size(); ++k)
    CHECK(preview.positions.row(bar.constrained[k]) == t4.row(static_cast<Eigen::Index>(k)));
  for (std::size_t i = after; i < seen.size(); ++i) {
    CHECK(seen[i].generation == 4);  // generation 3's iterate never follows the preview
    if (i > after) CHECK_FALSE(seen[i].preview);
  }
  // It is the global step for generation 4 from generation 3's rotations: close to the first
  // one the solver takes itself (from rotations one local step newer), far from generation 3's.
  const Eigen::MatrixX3d& solved_step = seen[after + 1].positions;
  const Eigen::MatrixX3d& generation3 = seen[after - 1].positions;
  CHECK(relative_difference(preview.positions, solved_step) < 0.2 * relative_difference(generation3, solved_step));

  // An update that is not one affine motion of the handle is solved, not previewed.
  Eigen::MatrixX3d bent = bar_targets(bar, 50.0, 1.0);
  bent(bent.rows() - 1, 1) += 0.05;
  const std::size_t after_bent = post_while_held(bar_targets(bar, 45.0, 0.9), 5, bent);
  CHECK(session.stats().previews == 1);
  REQUIRE(seen.size() > after_bent);
  CHECK_FALSE(seen[after_bent].preview);
  CHECK(seen[after_bent].generation == 6);

  // Previewed targets dropped by a structural change leave the screen: the next frame is the
  // pose solving continues from, for the targets it had.
  restructure_on_preview = true;
  const Eigen::MatrixX3d t7 = bar_targets(bar, 55.0, 1.1);
  const std::size_t after_drop = post_while_held(t7, 7, bar_targets(bar, 60.0, 1.2));
  REQUIRE(seen.size() > after_drop + 1);
  CHECK(seen[after_drop].preview);
  CHECK(seen[after_drop].generation == 8);
  CHECK_FALSE(seen[after_drop + 1].preview);
  CHECK(seen[after_drop + 1].generation == 7);
  for (std::size_t k = 0; k < bar.constrained.size(); ++k)
    CHECK(seen[after_drop + 1].positions.row(bar.constrained[k]) == t7.row(static_cast<Eigen::Index>(k)));
}

TEST_CASE("live session: targets waiting at a solve's first global step are previewed instead of it") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  for (int history : {0, 5}) {
    CAPTURE(history);
    std::vector<LiveFrame> seen;  // written by the worker; read here once it has settled
    std::atomic<bool> armed{false};
    const Eigen::MatrixX3d t4 = bar_targets(bar, 40.0, 0.8);
    LiveSession* session_ptr = nullptr;
    LiveSessionOptions options;
    // When the solve for generation 3 starts, generation 4 arrives: it waits through that
    // solve's first global step.
    options.solve_hook_for_testing = [&](std::uint64_t generation) {
      if (generation == 3 && armed.exchange(false)) session_ptr->post_targets(t4, 4);
    };
    options.publish_hook_for_testing = [&](const LiveFrame& f) { seen.push_back(f); };
    LiveSession session(options);
    session_ptr = &session;
    SolveOptions solve_options = tight_options();
    solve_options.anderson_history = history;
    session.post_structure(bar_structure(bar, {}, 0, solve_options));
    REQUIRE(session.wait_until_settled(hang_timeout));
    session.post_targets(bar_targets(bar, 10.0, 0.2), 1);
    REQUIRE(session.wait_until_settled(hang_timeout));
    session.post_targets(bar_targets(bar, 20.0, 0.4), 2);  // the drag's second update: the response
    REQUIRE(session.wait_until_settled(hang_timeout));
    const std::size_t after = seen.size();
    armed = true;
    session.post_targets(bar_targets(bar, 30.0, 0.6), 3);
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());
    REQUIRE(seen.size() > after + 1);
    const LiveFrame& preview = seen[after];
    CHECK(preview.preview);
    CHECK(preview.generation == 4);
    CHECK(preview.energy_history.empty());
    for (std::size_t k = 0; k < bar.constrained.size(); ++k)
      CHECK(preview.positions.row(bar.constrained[k]) == t4.row(static_cast<Eigen::Index>(k)));
    for (std::size_t i = after; i < seen.size(); ++i) CHECK(seen[i].generation == 4);  // 3 never shown
    CHECK(session.stats().previews == 1);
    CHECK(session.stats().generation == 4);
    // The solver's own first global step for generation 4 (one local step later) is close.
    const Eigen::MatrixX3d& solved = seen[after + 1].positions;
    CHECK(relative_difference(preview.positions, solved) < 0.2 * relative_difference(seen[after - 1].positions, solved));
  }
}

TEST_CASE("live session: a burst of 100 target posts costs one restart; the last target wins") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  std::atomic<bool> armed{false};
  std::latch entered(1), release(1);
  LiveSessionOptions options;
  options.iteration_hook_for_testing = [&](int) {
    if (armed.exchange(false)) {  // hold the worker inside its first iteration, once
      entered.count_down();
      release.wait();
    }
  };
  LiveSession session(options);
  session.post_structure(bar_structure(bar, {}));
  REQUIRE(session.wait_until_settled(hang_timeout));
  const LiveStats before = session.stats();

  armed = true;
  session.post_targets(bar_targets(bar, 10.0, 0.5), 1);
  entered.wait();  // the worker is iterating toward generation 1
  for (int g = 2; g <= 101; ++g) {
    session.post_targets(bar_targets(bar, 0.5 * g, 0.02 * g), static_cast<std::uint64_t>(g));
  }
  release.count_down();
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.take_error());

  const LiveStats after = session.stats();
  CHECK(after.restarts - before.restarts == 1);
  CHECK(after.mail.target_posts - before.mail.target_posts == 101);
  CHECK(after.mail.targets_superseded - before.mail.targets_superseded == 99);

  LiveFrame frame;
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.converged);
  CHECK(frame.generation == 101);
  const Eigen::MatrixX3d last = bar_targets(bar, 0.5 * 101, 0.02 * 101);
  const Eigen::MatrixX3d reference =
      synchronous_solve(*bar.mesh, bar.constrained, last, {}, tight_options());
  const double diff = relative_difference(frame.positions, reference);
  MESSAGE("after the burst: relative difference to the synchronous solve of the last target: " << diff);
  CHECK(diff <= warm_start_agreement);  // warm-started from the interrupted pose
  // And it is not the pose of an earlier target of the burst.
  const Eigen::MatrixX3d earlier = synchronous_solve(
      *bar.mesh, bar.constrained, bar_targets(bar, 0.5 * 100, 0.02 * 100), {}, tight_options());
  CHECK(relative_difference(frame.positions, earlier) > 1e-4);
}

TEST_CASE("live session: a structural change during a factorization supersedes it") {
  const BarCase a = make_bar_case(20, 3, 6.0);
  const BarCase b = make_bar_case(30, 2, 9.0);
  std::atomic<int> jobs{0};
  std::latch entered(1), release(1);
  LiveSessionOptions options;
  options.factorization_hook_for_testing = [&](std::uint64_t) {
    if (jobs.fetch_add(1) == 0) {  // the first factorization "takes long"
      entered.count_down();
      release.wait();
    }
  };
  LiveSession session(options);
  session.post_structure(bar_structure(a, bar_targets(a, 30.0, 1.0), 1));
  entered.wait();  // A is being factorized
  CHECK(session.stats().phase == LivePhase::factorizing);
  CHECK(session.stats().status.find("factorizing") != std::string::npos);
  session.post_structure(bar_structure(b, {}, 2));
  const Eigen::MatrixX3d Tb = bar_targets(b, 45.0, 1.5);
  session.post_targets(Tb, 3);  // meant for B, posted while B is still pending
  release.count_down();
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.take_error());

  const LiveStats s = session.stats();
  CHECK(s.factorizations == 1);          // A was never installed
  CHECK(s.structures_discarded + s.mail.structures_superseded == 1);
  CHECK(s.num_vertices == b.mesh->num_vertices());
  LiveFrame frame;
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.mesh == b.mesh);
  CHECK(frame.generation == 3);
  CHECK(frame.converged);
  const Eigen::MatrixX3d reference =
      synchronous_solve(*b.mesh, b.constrained, Tb, {}, tight_options());
  CHECK(relative_difference(frame.positions, reference) <= 1e-9);
}

TEST_CASE("live session: a new constrained set continues from the current pose") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  LiveSession session;
  session.post_structure(bar_structure(bar, bar_targets(bar, 40.0, 1.0), 1));
  REQUIRE(session.wait_until_settled(hang_timeout));
  LiveFrame bent;
  REQUIRE(drain_frames(session, bent));
  CHECK_FALSE(session.stats().last_precompute_reused);  // the first structure computes it

  // Same mesh, only the fixed end constrained now; no targets: it stays where the pose has it.
  StructuralChange change = bar_structure(bar, {}, 2);
  change.constrained = bar.fixed;
  session.post_structure(change);
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.take_error());
  CHECK(session.stats().last_precompute_reused);  // same mesh and settings: factorization only
  LiveFrame frame;
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.structure_id > bent.structure_id);
  for (int v : bar.fixed) CHECK(frame.positions.row(v) == bent.positions.row(v));
  // With the handle released the bar relaxes toward rest (it must have moved from the bent pose).
  CHECK(relative_difference(frame.positions, bent.positions) > 1e-3);

  // Other settings on the same mesh need their own precompute.
  StructuralChange rims = change;
  rims.settings.energy = EnergyVariant::spokes_rims;
  session.post_structure(rims);
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.stats().last_precompute_reused);

  // A different mesh starts from its own rest pose.
  const BarCase other = make_bar_case(10, 2, 4.0);
  session.post_structure(bar_structure(other, {}, 3));
  REQUIRE(session.wait_until_settled(hang_timeout));
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.mesh == other.mesh);
  CHECK_FALSE(session.stats().last_precompute_reused);
  CHECK(relative_difference(frame.positions, other.mesh->V) <= 1e-12);
}

TEST_CASE("live session: a start pose replaces the pose the next solve continues from") {
  // One iteration per solve, so the frame shows where the solve started: from the given pose,
  // exactly as the synchronous solver started from it (undo restores a pose this way).
  const BarCase bar = make_bar_case(24, 3, 8.0);
  SolveOptions one = tight_options();
  one.max_iterations = 1;
  LiveSession session;
  session.post_structure(bar_structure(bar, bar_targets(bar, 40.0, 1.0), 1, one));
  REQUIRE(session.wait_until_settled(hang_timeout));
  LiveFrame frame;
  REQUIRE(drain_frames(session, frame));
  const Eigen::MatrixX3d continued_from = frame.positions;

  const Eigen::MatrixX3d targets = bar_targets(bar, 20.0, 0.5);
  const auto start = std::make_shared<const Eigen::MatrixX3d>(
      synchronous_solve(*bar.mesh, bar.constrained, bar_targets(bar, -30.0, -1.0), {}, tight_options()));
  ArapSolver reference(*bar.mesh, {});
  reference.set_constrained_vertices(bar.constrained);
  const Eigen::MatrixX3d from_start = reference.solve(targets, start.get(), one).positions;
  const Eigen::MatrixX3d from_current = reference.solve(targets, &continued_from, one).positions;
  REQUIRE(relative_difference(from_start, from_current) > 1e-3);  // the two starts are told apart

  session.post_targets(targets, 2, start);
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.take_error());
  REQUIRE(drain_frames(session, frame));
  CHECK(frame.generation == 2);
  CHECK(relative_difference(frame.positions, from_start) <= 1e-12);

  // On a structural change too (the constrained set undone to the fixed end only).
  StructuralChange change = bar_structure(bar, {}, 3, one);
  change.constrained = bar.fixed;
  change.start_pose = start;
  session.post_structure(change);
  REQUIRE(session.wait_until_settled(hang_timeout));
  REQUIRE(drain_frames(session, frame));
  ArapSolver fixed_only(*bar.mesh, {});
  fixed_only.set_constrained_vertices(bar.fixed);
  Eigen::MatrixX3d held(static_cast<Eigen::Index>(bar.fixed.size()), 3);
  for (std::size_t k = 0; k < bar.fixed.size(); ++k) held.row(static_cast<Eigen::Index>(k)) = start->row(bar.fixed[k]);
  CHECK(relative_difference(frame.positions, fixed_only.solve(held, start.get(), one).positions) <= 1e-12);

  CHECK_THROWS_AS(session.post_targets(targets, 4,
                                       std::make_shared<const Eigen::MatrixX3d>(Eigen::MatrixX3d::Constant(
                                           bar.mesh->num_vertices(), 3, std::numeric_limits<double>::quiet_NaN()))),
                  InvalidInputError);
}

TEST_CASE("live session: a start pose put back as converged is shown as it is, without iterating") {
  // SR-ARAP's coupled rotations are state a pose alone does not give back: solving on from a
  // converged pose moves it, so undo, redo and reopening would land beside the pose seen.
  const BarCase bar = make_bar_case(24, 3, 8.0);
  SolveOptions options;
  options.max_iterations = 200;
  options.relative_tolerance = 1e-4;
  LiveSession session;
  LiveFrame frame;
  const StructuralChange first = post_sr_arap_bar(session, bar, options, frame);
  const auto answer = std::make_shared<const Eigen::MatrixX3d>(frame.positions);
  const double answer_energy = frame.energy;
  const Eigen::MatrixX3d answer_targets = bar_targets(bar, 40.0, 1.0);

  session.post_targets(bar_targets(bar, -20.0, -0.5), 2);  // elsewhere, as a later edit
  REQUIRE(session.wait_until_settled(hang_timeout));
  REQUIRE(drain_frames(session, frame));

  SUBCASE("the control: without the claim the solve goes on from the pose and moves it") {
    const std::uint64_t before = session.stats().total_iterations;
    session.post_targets(answer_targets, 3, answer);
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(session.stats().total_iterations > before);
    CHECK(relative_difference(frame.positions, *answer) > 0.0);
  }
  SUBCASE("with it: one converged frame at iteration 0, the very pose, no iteration") {
    const std::uint64_t before = session.stats().total_iterations;
    session.post_targets(answer_targets, 3, answer, StartPoseSolve{true, answer_energy});
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.generation == 3);
    CHECK(frame.converged);
    CHECK(frame.iteration == 0);
    CHECK(frame.energy == answer_energy);
    CHECK(frame.positions == *answer);
    const LiveStats stats = session.stats();
    CHECK(stats.total_iterations == before);
    CHECK(stats.phase == LivePhase::converged);
    CHECK_FALSE(session.take_error());

    // The next targets solve from it.
    session.post_targets(bar_targets(bar, 45.0, 1.0), 4);
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.generation == 4);
    CHECK(session.stats().total_iterations > before);
  }
  SUBCASE("a claim about other targets is not trusted: the pose is only a start") {
    const std::uint64_t before = session.stats().total_iterations;
    session.post_targets(bar_targets(bar, 30.0, 1.0), 3, answer, StartPoseSolve{true, answer_energy});
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(session.stats().total_iterations > before);
    CHECK(frame.converged);
    CHECK(frame.iteration > 0);
  }
  SUBCASE("on a structural change too, with the energy unknown") {
    StructuralChange change = first;
    change.generation = 3;
    change.start_pose = answer;
    change.start_pose_solve = StartPoseSolve{true, std::numeric_limits<double>::quiet_NaN()};
    change.options.max_iterations = 150;  // another setting: a new factorization
    const std::uint64_t before = session.stats().total_iterations;
    session.post_structure(change);
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.generation == 3);
    CHECK(frame.converged);
    CHECK(frame.iteration == 0);
    CHECK(std::isnan(frame.energy));
    CHECK(frame.positions == *answer);
    CHECK(session.stats().total_iterations == before);
  }
}

TEST_CASE("live session: a structural change's claim does not carry over to targets held during its factorization") {
  const BarCase bar = make_bar_case(24, 3, 8.0);
  SolveOptions options;
  options.relative_tolerance = 1e-4;
  std::atomic<int> jobs{0};
  std::latch entered(1), release(1);
  LiveSessionOptions session_options;
  session_options.factorization_hook_for_testing = [&](std::uint64_t) {
    if (jobs.fetch_add(1) == 1) {  // the second factorization waits for the test
      entered.count_down();
      release.wait();
    }
  };
  LiveSession session(session_options);
  LiveFrame frame;
  const StructuralChange first = post_sr_arap_bar(session, bar, options, frame);
  const auto answer = std::make_shared<const Eigen::MatrixX3d>(frame.positions);
  const double answer_energy = frame.energy;  // a claim's energy must be the pose's to be believed

  StructuralChange again = first;  // another iteration cap: a new factorization
  again.options.max_iterations = 150;
  again.generation = 2;
  again.start_pose = answer;
  again.start_pose_solve = StartPoseSolve{true, frame.energy};
  session.post_structure(again);
  entered.wait();
  SUBCASE("held targets without a pose of their own are solved") {
    session.post_targets(bar_targets(bar, 45.0, 1.0), 3);
    release.count_down();
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.generation == 3);
    CHECK(frame.iteration > 0);
    CHECK(relative_difference(frame.positions, *answer) > 1e-3);
  }
  SUBCASE("held targets with their own claimed pose settle on it") {
    session.post_targets(bar_targets(bar, 40.0, 1.0), 3, answer, StartPoseSolve{true, answer_energy});
    release.count_down();
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.generation == 3);
    CHECK(frame.iteration == 0);
    CHECK(frame.energy == answer_energy);
    CHECK(frame.positions == *answer);
  }
  SUBCASE("held targets with their own pose claimed at another energy are solved from it") {
    session.post_targets(bar_targets(bar, 40.0, 1.0), 3, answer, StartPoseSolve{true, 0.5 * answer_energy});
    release.count_down();
    REQUIRE(session.wait_until_settled(hang_timeout));
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.generation == 3);
    CHECK(frame.iteration > 0);
  }
  CHECK_FALSE(session.take_error());
}

TEST_CASE("live session: stop during a factorization returns within a bounded time") {
  const BarCase bar = make_bar_case(20, 3, 6.0);
  std::latch entered(1), release(1);
  LiveSessionOptions options;
  options.factorization_hook_for_testing = [&](std::uint64_t) {
    entered.count_down();
    release.wait();  // an uninterruptible factorization, until the test lets it go
  };
  auto session = std::make_unique<LiveSession>(options);
  session->post_structure(bar_structure(bar, bar_targets(bar, 30.0, 1.0)));
  entered.wait();
  const auto t0 = Clock::now();
  session->stop();
  const double stop_seconds = seconds_since(t0);
  MESSAGE("stop() while the factorizer is busy: " << 1e3 * stop_seconds << " ms");
  CHECK(stop_seconds < 30.0);  // hang detection only
  CHECK(session->stats().phase == LivePhase::stopped);
  // Posting after stop is harmless.
  CHECK_NOTHROW(session->post_structure(bar_structure(bar, {})));
  release.count_down();  // the helper finishes; the destructor joins it
  session.reset();
}

TEST_CASE("live session: stop during a real factorization and during solving") {
  const BarCase big = make_bar_case(400, 24, 40.0);  // ~40k vertices
  MESSAGE("mesh: " << big.mesh->num_vertices() << " vertices");
  {
    auto session = std::make_unique<LiveSession>();
    session->post_structure(bar_structure(big, bar_targets(big, 30.0, 4.0)));
    while (session->stats().phase == LivePhase::empty) std::this_thread::yield();
    const auto t0 = Clock::now();
    session->stop();
    const double stop_seconds = seconds_since(t0);
    const auto t1 = Clock::now();
    session.reset();
    const double destroy_seconds = seconds_since(t1);
    MESSAGE("mid-factorization: stop() " << 1e3 * stop_seconds << " ms, destructor (joins the "
            "factorizer) " << 1e3 * destroy_seconds << " ms");
    CHECK(stop_seconds < 30.0);
    CHECK(destroy_seconds < 300.0);
  }
  {
    std::latch iterating(3);
    LiveSessionOptions options;
    options.iteration_hook_for_testing = [&](int) {
      if (iterating.try_wait()) return;
      iterating.count_down();
    };
    auto session = std::make_unique<LiveSession>(options);
    SolveOptions endless;
    endless.max_iterations = std::numeric_limits<int>::max();
    endless.relative_tolerance = 0.0;
    session->post_structure(bar_structure(big, bar_targets(big, 30.0, 4.0), 0, endless));
    iterating.wait();
    const auto t0 = Clock::now();
    session->stop();
    const double stop_seconds = seconds_since(t0);
    MESSAGE("mid-solve: stop() " << 1e3 * stop_seconds << " ms (one iteration takes about "
            << 1e3 * session->stats().total_solving_seconds /
                   static_cast<double>(std::max<std::uint64_t>(session->stats().total_iterations, 1))
            << " ms)");
    CHECK(stop_seconds < 30.0);
    CHECK(session->stats().total_iterations >= 3);
  }
}

TEST_CASE("live session: the renderer never sees a torn frame") {
  const BarCase bar = make_bar_case(40, 3, 12.0);
  LiveSessionOptions options;
  options.publish_interval = std::chrono::microseconds(0);  // publish every iteration
  LiveSession session(options);
  SolveOptions loose;
  loose.max_iterations = 50;
  session.post_structure(bar_structure(bar, {}, 0, loose));
  REQUIRE(session.wait_until_settled(hang_timeout));

  std::atomic<bool> done{false};
  std::uint64_t taken = 0, bad = 0, sequence_errors = 0, generation_errors = 0;
  std::jthread renderer([&] {
    LiveFrame frame;
    std::uint64_t last_sequence = 0, last_generation = 0;
    auto check = [&] {
      ++taken;
      // The frame's "checksum": its float array and normals must be derived from exactly its
      // positions; a torn frame mixes two iterates.
      bool ok = frame.vertices.size() == static_cast<std::size_t>(3 * frame.positions.rows()) &&
                frame.normals.size() == frame.vertices.size() && frame.mesh &&
                frame.positions.rows() == frame.mesh->V.rows();
      for (Eigen::Index i = 0; ok && i < frame.positions.rows(); ++i) {
        for (int c = 0; c < 3; ++c) {
          ok = ok && frame.vertices[static_cast<std::size_t>(3 * i + c)] ==
                         static_cast<float>(frame.positions(i, c));
        }
      }
      if (!ok) ++bad;
      if (frame.sequence <= last_sequence) ++sequence_errors;
      if (frame.generation < last_generation) ++generation_errors;
      last_sequence = frame.sequence;
      last_generation = frame.generation;
    };
    while (!done.load()) {
      if (session.try_take_frame(frame)) check();
      else std::this_thread::yield();
    }
    while (session.try_take_frame(frame)) check();
  });
  for (int g = 1; g <= 300; ++g) {
    session.post_targets(bar_targets(bar, 0.2 * g, 0.01 * g), static_cast<std::uint64_t>(g));
    if (g % 10 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(session.wait_until_settled(hang_timeout));
  done = true;
  renderer.join();
  MESSAGE("frames taken: " << taken << " of " << session.stats().frames_published << " published");
  CHECK(taken > 0);
  CHECK(bad == 0);
  CHECK(sequence_errors == 0);
  CHECK(generation_errors == 0);
  CHECK_FALSE(session.take_error());
}

TEST_CASE("live session: exceptions in the worker reach take_error and the session recovers") {
  const BarCase bar = make_bar_case(16, 2, 5.0);

  SUBCASE("a std::exception thrown mid-solve") {
    std::atomic<int> throws_left{1};
    LiveSessionOptions options;
    options.iteration_hook_for_testing = [&](int iteration) {
      if (iteration == 2 && throws_left.fetch_sub(1) > 0) throw std::runtime_error("boom at iteration 2");
    };
    LiveSession session(options);
    session.post_structure(bar_structure(bar, bar_targets(bar, 20.0, 0.5), 1));
    REQUIRE(session.wait_until_settled(hang_timeout));
    const auto error = session.take_error();
    REQUIRE(error);
    CHECK(error->find("boom at iteration 2") != std::string::npos);
    CHECK(session.stats().phase == LivePhase::failed);
    CHECK(session.stats().status.find("boom") != std::string::npos);
    CHECK_FALSE(session.take_error());  // taken once

    // The next post solves normally.
    const Eigen::MatrixX3d T = bar_targets(bar, 25.0, 0.5);
    session.post_targets(T, 2);
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());
    LiveFrame frame;
    REQUIRE(drain_frames(session, frame));
    CHECK(frame.converged);
    CHECK(frame.generation == 2);
    CHECK(relative_difference(frame.positions, synchronous_solve(*bar.mesh, bar.constrained, T, {},
                                                                 tight_options())) <= warm_start_agreement);
  }

  SUBCASE("a non-standard exception") {
    LiveSessionOptions options;
    std::atomic<bool> once{true};
    options.iteration_hook_for_testing = [&](int) {
      if (once.exchange(false)) throw 42;
    };
    LiveSession session(options);
    session.post_structure(bar_structure(bar, bar_targets(bar, 20.0, 0.5), 1));
    REQUIRE(session.wait_until_settled(hang_timeout));
    const auto error = session.take_error();
    REQUIRE(error);
    CHECK(error->find("unknown exception") != std::string::npos);
  }

  SUBCASE("a factorization that fails (NaN in the mesh) and one that throws in the helper") {
    LiveSessionOptions options;
    std::atomic<bool> once{true};
    options.factorization_hook_for_testing = [&](std::uint64_t) {
      if (once.exchange(false)) throw SolverError("simulated factorization failure");
    };
    LiveSession session(options);
    session.post_structure(bar_structure(bar, {}));
    REQUIRE(session.wait_until_settled(hang_timeout));
    auto error = session.take_error();
    REQUIRE(error);
    CHECK(error->find("simulated factorization failure") != std::string::npos);
    CHECK(session.stats().phase == LivePhase::failed);
    // Targets for the failed structure are refused with a message, not a crash.
    session.post_targets(bar_targets(bar, 10.0, 0.0), 1);
    REQUIRE(session.wait_until_settled(hang_timeout));
    error = session.take_error();
    REQUIRE(error);
    CHECK(error->find("failed") != std::string::npos);
    // Said once per failed structure, not once per drag event.
    session.post_targets(bar_targets(bar, 11.0, 0.0), 2);
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());

    auto broken = std::make_shared<Mesh>(*bar.mesh);
    broken->V(3, 1) = std::numeric_limits<double>::quiet_NaN();
    StructuralChange change = bar_structure(bar, {});
    change.mesh = broken;
    session.post_structure(change);
    REQUIRE(session.wait_until_settled(hang_timeout));
    error = session.take_error();
    REQUIRE(error);
    MESSAGE("NaN mesh: " << *error);

    session.post_structure(bar_structure(bar, bar_targets(bar, 15.0, 0.2), 4));
    REQUIRE(session.wait_until_settled(hang_timeout));
    CHECK_FALSE(session.take_error());
    CHECK(session.stats().phase == LivePhase::converged);
  }
}

TEST_CASE("live session: bad posts throw on the caller's thread with the field named") {
  const BarCase bar = make_bar_case(8, 2, 3.0);
  LiveSession session;
  CHECK_THROWS_WITH_AS(session.post_targets(Eigen::MatrixX3d::Zero(2, 3), 1),
                       doctest::Contains("no structural change"), InvalidInputError);
  StructuralChange change = bar_structure(bar, {});
  change.mesh = nullptr;
  CHECK_THROWS_WITH_AS(session.post_structure(change), doctest::Contains("mesh is null"),
                       InvalidInputError);
  change = bar_structure(bar, {});
  change.constrained.push_back(bar.mesh->num_vertices());
  CHECK_THROWS_WITH_AS(session.post_structure(change), doctest::Contains("outside"), InvalidInputError);
  change = bar_structure(bar, {});
  change.constrained.push_back(change.constrained.front());
  CHECK_THROWS_WITH_AS(session.post_structure(change), doctest::Contains("repeated"), InvalidInputError);
  change = bar_structure(bar, Eigen::MatrixX3d::Zero(1, 3));
  CHECK_THROWS_WITH_AS(session.post_structure(change), doctest::Contains("rows"), InvalidInputError);

  session.post_structure(bar_structure(bar, {}));
  const auto k = static_cast<Eigen::Index>(bar.constrained.size());
  CHECK_THROWS_WITH_AS(session.post_targets(Eigen::MatrixX3d::Zero(k + 1, 3), 1),
                       doctest::Contains("rows"), InvalidInputError);
  Eigen::MatrixX3d nan = bar_targets(bar, 0.0, 0.0);
  nan(1, 2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH_AS(session.post_targets(nan, 1), doctest::Contains("row 1"), InvalidInputError);
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.take_error());
}

TEST_CASE("live session: at rest the worker sleeps (no iterations, no frames)") {
  const BarCase bar = make_bar_case(16, 2, 5.0);
  LiveSession session;
  session.post_structure(bar_structure(bar, bar_targets(bar, 20.0, 0.5)));
  REQUIRE(session.wait_until_settled(hang_timeout));
  const LiveStats a = session.stats();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const LiveStats b = session.stats();
  CHECK(b.total_iterations == a.total_iterations);
  CHECK(b.frames_published == a.frames_published);
  CHECK(b.iterations_per_second == 0.0);
  CHECK(b.phase == LivePhase::converged);
  CHECK(b.status.find("converged") != std::string::npos);
}

TEST_CASE("live session: solver_thread_nice lowers the worker's and the factorizer's priority only") {
  const BarCase bar = make_bar_case(12, 2, 4.0);
  const int ui_nice = this_thread_nice();
  std::atomic<int> worker_nice{-100}, factorizer_nice{-100};
  LiveSessionOptions options;
  options.solver_thread_nice = 5;
  options.iteration_hook_for_testing = [&](int) { worker_nice = this_thread_nice(); };
  options.factorization_hook_for_testing = [&](std::uint64_t) { factorizer_nice = this_thread_nice(); };
  LiveSession session(options);
  session.post_structure(bar_structure(bar, bar_targets(bar, 30.0, 1.0)));
  REQUIRE(session.wait_until_settled(hang_timeout));
  CHECK_FALSE(session.take_error());
  CHECK(this_thread_nice() == ui_nice);  // the caller (the UI thread) keeps its priority
  CHECK(worker_nice == std::min(ui_nice + 5, 19));
  CHECK(factorizer_nice == std::min(ui_nice + 5, 19));
}
