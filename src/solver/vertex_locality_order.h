#pragma once
// A renumbering of a mesh's vertices under which neighbours sit close in memory: the local
// step reads every cell's neighbour positions and the right-hand side every neighbour's
// rotation, and a file's own order (or a subdivision's, which appends the new vertices) puts
// half of them tens of kilobytes away. The solver works in this order inside and keeps the
// caller's order at its interface.
// Thread-safety: pure functions.
#include <vector>

#include "geometry/mesh.h"

namespace arapedit {

struct VertexOrder {
  std::vector<int> internal_of;  ///< caller's vertex → internal index
  std::vector<int> external_of;  ///< internal index → caller's vertex
};

/// Z-order (Morton) of the vertex positions on a 1024³ grid over the bounding box; ties keep
/// the caller's order. A flat or single-point mesh keeps its order along the axes it has.
VertexOrder morton_vertex_order(const Eigen::MatrixX3d& V);

/// `mesh`'s positions and triangles in `order` (attributes other than V and F are dropped: the
/// solver never reads them); triangles sorted by their lowest internal vertex, so a sweep over
/// them walks the positions forward.
Mesh reordered_mesh(const Mesh& mesh, const VertexOrder& order);

/// Rows of a #V×k matrix between the two orders (`Out` may differ from the input's storage order).
template <typename Out, typename In>
Out rows_to_internal(const In& external, const VertexOrder& order) {
  Out internal(external.rows(), external.cols());
  for (Eigen::Index i = 0; i < internal.rows(); ++i)
    internal.row(i) = external.row(order.external_of[static_cast<std::size_t>(i)]);
  return internal;
}
template <typename Out, typename In>
Out rows_to_external(const In& internal, const VertexOrder& order) {
  Out external(internal.rows(), internal.cols());
  for (Eigen::Index i = 0; i < internal.rows(); ++i)
    external.row(order.external_of[static_cast<std::size_t>(i)]) = internal.row(i);
  return external;
}

}  // namespace arapedit
