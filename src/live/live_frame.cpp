#include "live/live_frame.h"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "geometry/errors.h"

namespace arapedit {

void add_face_normals(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3i& F, Eigen::Index begin,
                      Eigen::Index end, float* sums) {
  // Unnormalized face normals (length = 2·area: the area weighting keeps slivers from tilting
  // the shading), summed straight into floats so publishing allocates nothing.
  const Eigen::Index n = positions.rows();
  for (Eigen::Index f = begin; f < end; ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n) {
      throw InvalidInputError("pack_frame_vertices: face " + std::to_string(f) +
                              " has a vertex index outside [0, " + std::to_string(n) + ")");
    }
    const Eigen::Vector3d pa = positions.row(a), pb = positions.row(b), pc = positions.row(c);
    const Eigen::Vector3f nf = (pb - pa).cross(pc - pa).cast<float>();
    for (const int v : {a, b, c}) {
      for (int k = 0; k < 3; ++k) sums[3 * v + k] += nf[k];
    }
  }
}

void finish_frame_vertices(const Eigen::MatrixX3d& positions, const float* more_sums, Eigen::Index begin,
                           Eigen::Index end, LiveFrame& frame) {
  float* out = frame.vertices.data();
  for (Eigen::Index i = begin; i < end; ++i) {
    for (int c = 0; c < 3; ++c) out[3 * i + c] = static_cast<float>(positions(i, c));
  }
  if (frame.normals.empty()) return;
  float* normal = frame.normals.data();
  for (Eigen::Index i = begin; i < end; ++i) {
    float* v = normal + 3 * i;
    if (more_sums) {
      for (int k = 0; k < 3; ++k) v[k] += more_sums[3 * i + k];
    }
    const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const float inv = (len > 0.0f && std::isfinite(len)) ? 1.0f / len : 0.0f;
    for (int k = 0; k < 3; ++k) v[k] *= inv;
  }
}

void pack_frame_vertices(const Eigen::MatrixX3d& positions, const Eigen::MatrixX3i& F,
                         bool with_normals, LiveFrame& frame) {
  const Eigen::Index n = positions.rows();
  frame.vertices.resize(static_cast<std::size_t>(3 * n));
  if (with_normals) {
    frame.normals.assign(static_cast<std::size_t>(3 * n), 0.0f);
    add_face_normals(positions, F, 0, F.rows(), frame.normals.data());
  } else {
    frame.normals.clear();
  }
  finish_frame_vertices(positions, nullptr, 0, n, frame);
}

}  // namespace arapedit
