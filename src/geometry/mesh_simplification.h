#pragma once
// simplify_by_vertex_removal: a coarser triangle list over the *same* vertices, by quadric-error
// half-edge collapses (Garland & Heckbert 1997 quadrics; each collapse removes one vertex u by
// merging it into a neighbour v that keeps its position). Because no vertex moves and none is
// created, the result indexes the original vertex array: any pose of the mesh — e.g. every live
// solver frame — is also a pose of the simplified surface with no mapping or extra upload. The
// editor draws it while the user drags (llvmpipe's cost is per triangle).
//
// Topology is kept: a collapse is taken only if it passes the link condition and does not fold or
// flip a triangle, so a closed, consistently oriented surface stays closed and oriented (the
// renderer's back-face culling stays valid). Boundary, non-manifold and degenerate-face vertices
// are never removed.
//
// Shapes: V #V×3 positions, F #F×3 vertex indices (counter-clockwise). Result: #F'×3 indices into
// the same V, #F' ≤ max(target, what the constraints allow), winding preserved.
// \throw InvalidInputError for indices out of range or a negative target.
// Thread-safety: reentrant (no shared state). O(#F log #F).
#include <Eigen/Core>

namespace arapedit {

struct SimplificationOptions {
  int target_faces = 20000;  ///< stop once at most this many triangles are left
  /// A collapse may turn no triangle's normal by more than this (cosine of the angle).
  double min_normal_cosine = 0.2;
};

struct SimplifiedTriangles {
  Eigen::MatrixX3i F;       ///< #F'×3 indices into the input V
  int removed_vertices = 0; ///< collapses taken
  /// The largest collapse cost accepted: quadric error plus a 1e-3 × squared edge length tie-break
  /// (squared distance units).
  double max_collapse_error = 0.0;
};

SimplifiedTriangles simplify_by_vertex_removal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                               const SimplificationOptions& options = {});

}  // namespace arapedit
