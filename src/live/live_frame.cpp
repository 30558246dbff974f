#include "live/live_frame.h"

#include "geometry/vertex_normals.h"

namespace arapedit {

void finish_frame_vertices(const Eigen::MatrixX3d& positions, const float* more_sums, Eigen::Index begin,
                           Eigen::Index end, LiveFrame& frame) {
  pack_positions(positions, begin, end, frame.vertices.data());
  if (!frame.normals.empty()) normalize_vertex_normals(frame.normals.data(), more_sums, begin, end);
}

void pack_frame_vertices(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3i& F,
                         bool with_normals, LiveFrame& frame) {
  const Eigen::Index n = positions.rows();
  frame.vertices.resize(static_cast<std::size_t>(3 * n));
  if (with_normals) {
    frame.normals.assign(static_cast<std::size_t>(3 * n), 0.0f);
    add_face_area_normals(positions, F, 0, F.rows(), frame.normals.data());
  } else {
    frame.normals.clear();
  }
  finish_frame_vertices(positions, nullptr, 0, n, frame);
}

}  // namespace arapedit
