#pragma once
// An estimate of the per-vertex r of the r-ring energy (energies/r_ring_cells.h) from a
// world-space size, so the rigidity scale no longer depends on the mesh resolution: the same
// fraction of the bounding-box diagonal (the triangles' box: a vertex in no triangle is no part
// of the size) gives twice the r on a mesh with half the edge length.
//
// Each vertex's local edge length h_v is the mean edge length of its incident triangles
// (every triangle's three edges: on a regular grid all triangles are congruent, so h is the
// same at corners, borders and inside, unlike the mean of the spokes alone). From vertex i the
// estimate walks ring by ring; stepping from ring k − 1 to ring k covers the mean h of ring
// k − 1's vertices. r_i is the ring count whose covered length is nearest the target length,
// clamped to [1, max_radius] (and to the rings the vertex's component has).
// Shapes: mesh V #V×3, F #F×3; the result holds one r per vertex (vertices in no triangle get 1).
// Thread-safety: pure function, reentrant.
#include <vector>

#include "geometry/mesh.h"
#include "solver/solver_settings.h"

namespace arapedit {

/// Largest max_radius accepted: the solver's own bound on a radius.
inline constexpr int kMaxEstimatedRingRadius = kMaxRingRadius;

struct RingRadiusEstimate {
  std::vector<int> radius;     ///< #V values in [1, max_radius], for SolverSettings::vertex_ring_radius
  double target_length = 0.0;  ///< fraction × the triangles' bounding-box diagonal (world units)
};

/// \throw InvalidInputError naming the argument: `fraction` not in (0, 1], `max_radius` not in
///        [1, kMaxEstimatedRingRadius], or a non-finite vertex position (naming the vertex) or an
///        empty or zero-size mesh.
RingRadiusEstimate estimate_ring_radius(const Mesh& mesh, double fraction, int max_radius);

}  // namespace arapedit
