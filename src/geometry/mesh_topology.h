#pragma once
// Whole-mesh topology predicates that consumers decide on, e.g. the renderer, which culls
// back faces only when no back face can ever be seen from outside the surface.
// Shapes: F is #F×3 vertex indices, V is #V×3 positions.
// Thread-safety: reentrant free functions.
#include <Eigen/Core>

namespace arapedit {

/// True when the triangles form closed, consistently oriented surfaces: every directed edge
/// (a, b) of a face occurs exactly once and its reverse (b, a) exactly once — so there is no
/// boundary, no non-manifold edge, no flipped face and no degenerate (repeated-index) face.
/// Empty F: false. O(#F · max valence).
bool is_closed_oriented(const Eigen::MatrixX3i& F);

/// is_closed_oriented(F), and every connected component encloses a positive signed volume
/// (normals by the right-hand rule point outward), so from outside only front faces (counter-
/// clockwise on screen) are visible. V is #V×3; F's indices must be < #V. O(#F · max valence).
bool is_closed_outward(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace arapedit
