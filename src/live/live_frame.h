#pragma once
// One complete pose published by the live solve session for the renderer: the exact double
// positions (for saving and picking), the same positions as a float array ready for a vertex
// buffer upload, per-vertex normals, and what the pose reflects (target generation, iteration,
// energy). Frames travel through a TripleBuffer and are recycled, so their storage is reused.
//
// Thread-safety: a plain value; owned by one thread at a time (the triple buffer hands it over).
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"

namespace arapedit {

struct LiveFrame {
  /// The mesh whose vertices these are (connectivity F, attributes). Compare the pointer (or
  /// structure_id) with the last frame's to know when index buffers must be re-uploaded.
  std::shared_ptr<const Mesh> mesh;
  Eigen::MatrixX3d positions;  ///< #V×3, exactly the solver's iterate
  std::vector<float> vertices; ///< 3·#V floats, x0 y0 z0 x1 …: positions ready for upload
  std::vector<float> normals;  ///< 3·#V floats, unit area-weighted vertex normals (or empty)
  std::uint64_t structure_id = 0;  ///< increases with every structural change that was installed
  std::uint64_t generation = 0;    ///< generation of the targets this pose is iterated toward
  std::uint64_t sequence = 0;      ///< 1, 2, 3… per published frame of the session
  /// Iteration of the current solve: 0 = not iterated yet, or the first iteration's global
  /// step shown before its local step (then energy is NaN: not evaluated yet).
  int iteration = 0;
  double energy = 0.0;             ///< ARAP energy of `positions` (NaN: see iteration)
  /// Energy after each iteration 1..iteration of the current solve (index k = iteration k+1),
  /// so a plot is complete even though a renderer takes only some of the frames.
  std::vector<double> energy_history;
  bool converged = false;          ///< the solve for `generation` has finished
  /// A drag's preview: the solver's newest iterate for older targets plus the global step's
  /// linear response to these (solver/affine_drag_response.h), shown before the solver took
  /// them (iteration 0, energy NaN, no energy history).
  bool preview = false;
  std::chrono::steady_clock::time_point published_at{};
};

/// Fills frame.vertices (and frame.normals when `with_normals`) from `positions` (#V×3) and
/// triangles `F` (#F×3, indices into positions). Reuses the frame's storage.
/// Degenerate vertices (no incident area) get a zero normal.
/// \throw InvalidInputError if a face index is out of range.
void pack_frame_vertices(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3i& F,
                         bool with_normals, LiveFrame& frame);

// The second pass of pack_frame_vertices, for callers that split it between threads: the first,
// face ranges each into their own sums, is add_face_area_normals (geometry/vertex_normals.h).

/// For vertices [begin, end): frame.vertices from positions and, when frame.normals holds
/// sums, the unit normal of those sums plus `more_sums` (null when there are none). The
/// frame's arrays are sized already (3·#V floats).
void finish_frame_vertices(const Eigen::MatrixX3d& positions, const float* more_sums, Eigen::Index begin,
                           Eigen::Index end, LiveFrame& frame);

}  // namespace arapedit
