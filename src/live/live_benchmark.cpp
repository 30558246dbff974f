#include "live/live_benchmark.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "geometry/procedural_shapes.h"
#include "live/live_session.h"
#include "solver/benchmark_scenario.h"

namespace arapedit {

namespace {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

constexpr auto settle_timeout = std::chrono::minutes(10);

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto tv = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return tv(usage.ru_utime) + tv(usage.ru_stime);
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

// The handle's rigid motion along the drag: its centroid follows a 90° circular arc (bulging
// toward +z, or +y when the chord is along z) from rest to the scenario's final position while
// the rotation angle grows linearly. t in [0, 1].
class ArcDrag {
 public:
  ArcDrag(const Mesh& mesh, const BenchmarkScenario& scenario)
      : scenario_(scenario), rest_(mesh.V) {
    centroid_.setZero();
    for (int v : scenario.handle) centroid_ += rest_.row(v).transpose();
    centroid_ /= static_cast<double>(std::max<std::size_t>(scenario.handle.size(), 1));
    // Recover the scenario's rotation angle about z (it is a rotation about z by construction).
    angle_ = std::atan2(scenario.rotation(1, 0), scenario.rotation(0, 0));
    const Eigen::Vector3d chord = scenario.translation;
    chord_length_ = chord.norm();
    u_ = chord_length_ > 0 ? Eigen::Vector3d(chord / chord_length_) : Eigen::Vector3d::UnitX();
    Eigen::Vector3d up = std::abs(u_.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    p_ = (up - up.dot(u_) * u_).normalized();
    const double half_angle = 0.25 * M_PI;  // 90° arc
    radius_ = chord_length_ / (2.0 * std::sin(half_angle));
    const double h = radius_ * std::cos(half_angle);
    center_ = centroid_ + 0.5 * chord - h * p_;  // relative to the chord midpoint
    alpha0_ = std::atan2(h, -0.5 * chord_length_);
    alpha1_ = std::atan2(h, 0.5 * chord_length_);
  }

  // K×3 targets: the fixed vertices at rest, then the handle moved.
  [[nodiscard]] Eigen::MatrixX3d targets(double t) const {
    const auto& idx = scenario_.constraints.indices;
    Eigen::MatrixX3d T(static_cast<Eigen::Index>(idx.size()), 3);
    const double a = alpha0_ + (alpha1_ - alpha0_) * t;
    const Eigen::Vector3d c =
        chord_length_ > 0 ? Eigen::Vector3d(center_ + radius_ * (std::cos(a) * u_ + std::sin(a) * p_))
                          : centroid_;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle_ * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const std::size_t num_fixed = scenario_.fixed.size();
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const Eigen::Vector3d x = rest_.row(idx[k]).transpose();
      const Eigen::Vector3d y = k < num_fixed ? x : Eigen::Vector3d(c + R * (x - centroid_));
      T.row(static_cast<Eigen::Index>(k)) = y.transpose();
    }
    return T;
  }

 private:
  const BenchmarkScenario& scenario_;
  const Eigen::MatrixX3d& rest_;
  Eigen::Vector3d centroid_, u_, p_, center_;
  double angle_ = 0, chord_length_ = 0, radius_ = 0, alpha0_ = 0, alpha1_ = 0;
};

void throw_if_error(LiveSession& session) {
  if (auto error = session.take_error()) throw SolverError("live benchmark: " + *error);
}

// Waits for the session to settle, printing its status every second (factorization progress).
void wait_settled(LiveSession& session, const std::string& label) {
  const auto deadline = Clock::now() + settle_timeout;
  while (!session.wait_until_settled(std::chrono::seconds(1))) {
    throw_if_error(session);
    if (Clock::now() > deadline) throw SolverError("live benchmark: " + label + " did not settle");
    const LiveStats s = session.stats();
    if (s.phase == LivePhase::factorizing) {
      std::printf("  [%s] %s (%.1f s)\n", label.c_str(), s.status.c_str(), s.factorizing_for_seconds);
    } else {
      std::printf("  [%s] %s, iteration %d\n", label.c_str(), s.status.c_str(), s.iteration);
    }
    std::fflush(stdout);
  }
  throw_if_error(session);
}

}  // namespace

LiveDragFigures measure_live_drag(const Mesh& mesh_in, const std::string& label,
                                  const LiveBenchmarkOptions& options) {
  if (options.updates < 1) throw InvalidInputError("live benchmark: updates must be >= 1");
  if (!(options.rate_hz > 0)) throw InvalidInputError("live benchmark: rate_hz must be > 0");
  auto mesh = std::make_shared<const Mesh>(mesh_in);
  const BenchmarkScenario scenario = make_benchmark_scenario(*mesh);
  const ArcDrag drag(*mesh, scenario);

  LiveDragFigures fig;
  fig.label = label;
  fig.num_vertices = mesh->num_vertices();
  fig.updates = options.updates;

  LiveSession session;
  StructuralChange change;
  change.mesh = mesh;
  change.constrained = scenario.constraints.indices;
  change.settings = options.settings;
  change.options.max_iterations = options.max_iterations;
  change.options.relative_tolerance = options.relative_tolerance;
  change.options.anderson_history = options.anderson_history;
  change.targets = drag.targets(0.0);
  change.generation = 0;
  session.post_structure(change);
  wait_settled(session, label);
  fig.factorization_seconds = session.stats().last_factorization_seconds;

  LiveFrame frame;
  while (session.try_take_frame(frame)) {
  }

  // The drag. post_times[g] for generation g = 1..updates; latency of g = time the first frame
  // with generation >= g was taken (a later generation shows g's motion and more).
  std::vector<Clock::time_point> post_times(static_cast<std::size_t>(options.updates) + 1);
  std::vector<double> latencies, solved_latencies;
  std::uint64_t next_unseen = 1, next_unsolved = 1;
  auto poll = [&] {
    while (session.try_take_frame(frame)) {
      const auto now = Clock::now();
      ++fig.frames_taken;
      for (; next_unseen <= frame.generation && next_unseen < post_times.size(); ++next_unseen) {
        latencies.push_back(Seconds(now - post_times[next_unseen]).count());
      }
      for (; !frame.preview && next_unsolved <= frame.generation && next_unsolved < post_times.size(); ++next_unsolved) {
        solved_latencies.push_back(Seconds(now - post_times[next_unsolved]).count());
      }
      if (frame.converged && frame.generation == static_cast<std::uint64_t>(options.updates)) {
        return true;
      }
    }
    return false;
  };

  const LiveStats before = session.stats();
  const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / options.rate_hz));
  const auto t0 = Clock::now();
  bool converged_frame = false;
  for (int g = 1; g <= options.updates; ++g) {
    const auto due = t0 + g * period;
    while (Clock::now() < due) {
      poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    post_times[static_cast<std::size_t>(g)] = Clock::now();
    session.post_targets(drag.targets(static_cast<double>(g) / options.updates),
                         static_cast<std::uint64_t>(g));
  }
  const auto last_post = post_times.back();
  const LiveStats at_drag_end = session.stats();
  const double drag_seconds = Seconds(last_post - t0).count();

  const auto deadline = Clock::now() + settle_timeout;
  while (!(converged_frame = poll())) {
    throw_if_error(session);
    const LiveStats s = session.stats();
    if (s.phase == LivePhase::capped || Clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto settled_at = Clock::now();
  // A capped final solve publishes an unconverged last frame: take it so the figures are honest.
  poll();
  throw_if_error(session);
  const LiveStats after = session.stats();

  fig.latencies_measured = static_cast<int>(latencies.size());
  fig.latency_p50 = percentile(latencies, 0.50);
  fig.latency_p95 = percentile(latencies, 0.95);
  fig.latency_max = latencies.empty() ? 0.0 : *std::max_element(latencies.begin(), latencies.end());
  fig.solved_latency_p50 = percentile(solved_latencies, 0.50);
  fig.solved_latency_p95 = percentile(solved_latencies, 0.95);
  fig.drag_iterations = at_drag_end.total_iterations - before.total_iterations;
  fig.iterations_per_second = drag_seconds > 0 ? fig.drag_iterations / drag_seconds : 0.0;
  fig.restarts = at_drag_end.restarts - before.restarts;
  fig.previews = at_drag_end.previews - before.previews;
  fig.settled = converged_frame;
  fig.settle_seconds = Seconds(settled_at - last_post).count();
  fig.settle_iterations = after.iteration;
  fig.settle_iterations_per_second =
      fig.settle_seconds > 0 ? (after.total_iterations - at_drag_end.total_iterations) / fig.settle_seconds : 0.0;

  // Idle: the worker and the factorizer should both be blocked on condition variables.
  session.wait_until_settled(std::chrono::seconds(10));
  const double cpu0 = cpu_seconds();
  const auto idle0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double idle_wall = Seconds(Clock::now() - idle0).count();
  fig.idle_cpu_percent = 100.0 * (cpu_seconds() - cpu0) / idle_wall;

  // A handle set changes (a vertex leaves the moved group) while the pose stays where the drag
  // left it: what a click in the editor costs before the mesh follows again.
  StructuralChange changed = change;
  changed.constrained.pop_back();
  changed.targets = drag.targets(1.0).topRows(static_cast<Eigen::Index>(changed.constrained.size()));
  changed.generation = static_cast<std::uint64_t>(options.updates) + 1;
  while (session.try_take_frame(frame)) {
  }
  const auto change_posted = Clock::now();
  session.post_structure(changed);
  const auto change_deadline = change_posted + settle_timeout;
  for (;;) {
    throw_if_error(session);
    if (session.try_take_frame(frame) && frame.generation >= changed.generation) break;
    if (Clock::now() > change_deadline) throw SolverError("live benchmark: " + label + " handle change timed out");
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  fig.handle_change_first_frame_seconds = Seconds(Clock::now() - change_posted).count();
  const LiveStats changed_stats = session.stats();
  fig.handle_change_factorization_seconds = changed_stats.last_factorization_seconds;
  fig.handle_change_reused_precompute = changed_stats.last_precompute_reused;
  return fig;
}

int run_live_benchmark(const LiveBenchmarkOptions& options) {
  if (options.mesh.empty()) throw InvalidInputError("live benchmark: no mesh given");
  if (options.subdivision_levels < 0 || options.subdivision_levels > 3) {
    throw InvalidInputError("live benchmark: subdivision_levels must be in [0, 3]");
  }
  std::vector<std::pair<std::string, Mesh>> meshes;
  meshes.emplace_back(options.mesh.stem().string(), read_mesh(options.mesh));
  for (int level = 1; level <= options.subdivision_levels; ++level) {
    meshes.emplace_back(options.mesh.stem().string() + " subdivided ×" + std::to_string(level),
                        subdivide_midpoint(meshes.back().second));
  }

  std::printf("arapedit bench live: %d target updates at %.0f Hz along a 90° arc, %d solver threads,"
              " tolerance %g, cap %d iterations per solve, Anderson history %d\n",
              options.updates, options.rate_hz, options.settings.threads,
              options.relative_tolerance, options.max_iterations, options.anderson_history);
  std::printf("latency = target post → first frame reflecting it taken by a consumer polling every 1 ms\n\n");
  std::fflush(stdout);
  for (const auto& [label, mesh] : meshes) {
    const LiveDragFigures f = measure_live_drag(mesh, label, options);
    std::printf("%s: %d vertices\n", f.label.c_str(), f.num_vertices);
    std::printf("  factorization                %8.3f s\n", f.factorization_seconds);
    std::printf("  latency p50 / p95 / max      %8.1f / %.1f / %.1f ms  (%d of %d updates observed)\n",
                1e3 * f.latency_p50, 1e3 * f.latency_p95, 1e3 * f.latency_max,
                f.latencies_measured, f.updates);
    std::printf("  ... to a non-preview frame   %8.1f / %.1f ms  (p50 / p95: previews left out; on a big mesh they\n"
                "                                            replace most of the solver's own frames during a drag)\n",
                1e3 * f.solved_latency_p50, 1e3 * f.solved_latency_p95);
    std::printf("  iterations/s during the drag %8.1f  (%llu iterations, %llu restarts, %llu frames taken, %llu previews)\n",
                f.iterations_per_second, static_cast<unsigned long long>(f.drag_iterations),
                static_cast<unsigned long long>(f.restarts),
                static_cast<unsigned long long>(f.frames_taken), static_cast<unsigned long long>(f.previews));
    std::printf("  converged after the drag     %8.3f s  (%d iterations, %.1f iterations/s%s)\n",
                f.settle_seconds, f.settle_iterations, f.settle_iterations_per_second,
                f.settled ? "" : ", NOT converged: iteration cap or timeout");
    std::printf("  CPU when idle                %8.2f %% of one core (getrusage over 1 s)\n",
                f.idle_cpu_percent);
    std::printf("  new handle set, same mesh    %8.3f s factorization%s; first frame %.3f s after the post\n\n",
                f.handle_change_factorization_seconds,
                f.handle_change_reused_precompute ? " (mesh precompute reused)" : " (full precompute)",
                f.handle_change_first_frame_seconds);
    std::fflush(stdout);
  }

  if (options.measure_stop) {
    // Stop in the middle of a factorization of the largest mesh: stop() returns within one
    // iteration; the destructor waits for the helper's uninterruptible factorization.
    const auto& [label, mesh] = meshes.back();
    auto shared = std::make_shared<const Mesh>(mesh);
    const BenchmarkScenario scenario = make_benchmark_scenario(*shared);
    auto session = std::make_unique<LiveSession>();
    StructuralChange change;
    change.mesh = shared;
    change.constrained = scenario.constraints.indices;
    change.settings = options.settings;
    change.targets = scenario.constraints.targets;
    const auto posted = Clock::now();
    session->post_structure(change);
    while (session->stats().phase != LivePhase::factorizing) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double into = Seconds(Clock::now() - posted).count();
    const auto s0 = Clock::now();
    session->stop();
    const double stop_seconds = Seconds(Clock::now() - s0).count();
    const auto d0 = Clock::now();
    session.reset();
    const double destroy_seconds = Seconds(Clock::now() - d0).count();
    std::printf("stop mid-factorization (%s, %d vertices, %.2f s into it): stop() %.1f ms,"
                " destructor (joins the factorizer) %.3f s\n",
                label.c_str(), shared->num_vertices(), into, 1e3 * stop_seconds, destroy_seconds);
  }
  return 0;
}

}  // namespace arapedit
