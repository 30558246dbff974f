#pragma once
// `arapedit bench live`: replays a recorded drag through a LiveSession, the way the editor
// drives it, and measures what a user feels: how soon a handle move shows up on screen, how
// fast the solver iterates meanwhile, how long the pose takes to settle after the mouse stops,
// and whether the session really sleeps at rest.
//
// The drag: the benchmark scenario of the solver (lowest 5% of vertices by y fixed, highest 5%
// the handle), the handle carried along a 90° circular arc from rest to the scenario's final
// transform (45° about z, 0.25 × bbox diagonal along +x), `updates` target posts at `rate_hz`.
// A consumer polls try_take_frame every millisecond like an unthrottled renderer.
//
// Thread-safety: the functions are reentrant; each call owns its sessions.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "solver/solver_settings.h"

namespace arapedit {

struct LiveBenchmarkOptions {
  std::filesystem::path mesh;  ///< e.g. ../shared/meshes/armadillo.obj (required)
  /// The drag also runs on the mesh subdivided 1..levels times (1: ≈173k vertices for armadillo).
  int subdivision_levels = 1;
  int updates = 300;           ///< target posts in the drag
  double rate_hz = 60.0;       ///< posting rate
  SolverSettings settings;
  int max_iterations = 1000;   ///< per solve (each restart starts a new count), as `arapedit bench`
  double relative_tolerance = 1e-4;
  int anderson_history = 0;    ///< SolveOptions::anderson_history (0 = the paper's iterations)
  /// Measure stop() and destruction of a session in the middle of factorizing the largest mesh.
  bool measure_stop = true;
};

/// What one replayed drag measured. Times in seconds.
struct LiveDragFigures {
  std::string label;
  int num_vertices = 0;
  int updates = 0;
  double factorization_seconds = 0;
  double latency_p50 = 0, latency_p95 = 0, latency_max = 0;  ///< post → first frame taken
  /// Post → first frame taken that the solver iterated toward it (or newer targets), previews
  /// left out: what the preview saves.
  double solved_latency_p50 = 0, solved_latency_p95 = 0;
  int latencies_measured = 0;            ///< generations whose first frame was observed
  double iterations_per_second = 0;      ///< wall-clock rate during the drag
  std::uint64_t drag_iterations = 0;
  std::uint64_t restarts = 0;            ///< solves cancelled by newer targets during the drag
  std::uint64_t frames_taken = 0;        ///< frames the consumer took during the drag
  std::uint64_t previews = 0;            ///< drag previews published (LiveFrame::preview)
  double settle_seconds = 0;             ///< last post → converged frame for it
  int settle_iterations = 0;             ///< iterations of that final solve
  /// Rate of that final, uninterrupted solve: against iterations_per_second it shows what the
  /// restarts during the drag cost, whatever the machine's load.
  double settle_iterations_per_second = 0;
  bool settled = false;                  ///< false: the final solve hit the cap or timed out
  double idle_cpu_percent = 0;           ///< process CPU over a 1 s idle window, % of one core
  /// A new handle set on the same mesh after the drag (the moved handles lose their last
  /// vertex): its factorization, and post → first frame of the new structure taken.
  double handle_change_factorization_seconds = 0;
  double handle_change_first_frame_seconds = 0;
  bool handle_change_reused_precompute = false;
};

/// Replays the drag on `mesh` (already loaded). \throw InvalidInputError for an unusable mesh,
/// SolverError if the session reports an error or does not settle within 10 minutes.
LiveDragFigures measure_live_drag(const Mesh& mesh, const std::string& label,
                                  const LiveBenchmarkOptions& options);

/// Reads options.mesh, runs the drag on it and on its subdivisions, prints the figures (and the
/// stop-mid-factorization timings) to stdout. Returns the process exit code (0 on success).
/// \throw IOError / InvalidInputError when the mesh cannot be read; SolverError as above.
int run_live_benchmark(const LiveBenchmarkOptions& options);

}  // namespace arapedit
