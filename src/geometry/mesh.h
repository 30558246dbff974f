#pragma once
// A triangle mesh as the solver and the renderer see it, plus the attributes a round trip
// through OBJ must keep. Vertex order is exactly the file's order: sessions and constraint
// files refer to vertices by index.
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace arapedit {

struct Mesh {
  Eigen::MatrixX3d V;  ///< #V×3 vertex positions
  Eigen::MatrixX3i F;  ///< #F×3 triangles, 0-based indices into V, counter-clockwise

  // Optional attributes (empty when the file had none). They never influence the solver.
  Eigen::MatrixX2d UV;       ///< #UV×2 texture coordinates
  Eigen::MatrixX3i F_uv;     ///< #F×3 indices into UV (empty, or one row per triangle)
  Eigen::MatrixX3d N;        ///< #N×3 normals as read from the file
  Eigen::MatrixX3i F_normal; ///< #F×3 indices into N (empty, or one row per triangle)
  Eigen::MatrixX3d vertex_colors; ///< #V×3 in [0,1] (COFF, PLY), or empty

  [[nodiscard]] int num_vertices() const { return static_cast<int>(V.rows()); }
  [[nodiscard]] int num_faces() const { return static_cast<int>(F.rows()); }
};

/// Axis-aligned bounding box of V. An empty mesh gives min = max = 0.
/// ‖d‖, without the squares' underflow or overflow: a box 1e-200 across is not 0 long, nor one
/// 1e200 across infinite. Where the plain norm is fine (every real mesh) it is that norm, bit
/// for bit, so scenarios built from it do not move.
[[nodiscard]] inline double diagonal_length(const Eigen::Vector3d& d) {
  const double plain = d.norm();
  return (plain > 0.0 && plain < std::numeric_limits<double>::infinity()) || (d.array() == 0.0).all() ? plain : d.stableNorm();
}

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  [[nodiscard]] Eigen::Vector3d center() const { return 0.5 * (min + max); }
  [[nodiscard]] double diagonal() const { return diagonal_length(max - min); }
};
BoundingBox bounding_box(const Eigen::MatrixX3d& V);
/// 1 for each of the num_vertices vertices some triangle of F uses (indices in range), else 0.
std::vector<char> vertices_in_triangles(int num_vertices, const Eigen::MatrixX3i& F);

/// The box of the vertices the triangles F use (indices in range; all of V when F is empty):
/// what is drawn, so framing it never shrinks the mesh to a speck beside stray vertices.
BoundingBox bounding_box_of_faces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace arapedit
