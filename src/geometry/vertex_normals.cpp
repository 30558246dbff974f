#include "geometry/vertex_normals.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace arapedit {
namespace {

// `position(i, out)` writes vertex i's x, y, z as Scalar; F's columns are read as three
// sequential streams. The cross product is taken in Scalar and summed as float.
template <typename Scalar, typename Position>
void accumulate(const Eigen::MatrixX3i& F, Eigen::Index begin, Eigen::Index end, Eigen::Index num_vertices,
                Position position, float* sums) {
  const int* f0 = F.col(0).data();
  const int* f1 = F.col(1).data();
  const int* f2 = F.col(2).data();
  const auto n = static_cast<unsigned>(num_vertices);
  for (Eigen::Index f = begin; f < end; ++f) {
    const int ia = f0[f], ib = f1[f], ic = f2[f];
    // One unsigned comparison per index also catches negative ones.
    if (static_cast<unsigned>(ia) >= n || static_cast<unsigned>(ib) >= n || static_cast<unsigned>(ic) >= n) {
      throw InvalidInputError("vertex normals: face " + std::to_string(f) + " has a vertex index outside [0, " +
                              std::to_string(num_vertices) + ")");
    }
    Scalar a[3], b[3], c[3];
    position(ia, a);
    position(ib, b);
    position(ic, c);
    const Scalar ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const Scalar vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const auto cx = static_cast<float>(uy * vz - uz * vy);
    const auto cy = static_cast<float>(uz * vx - ux * vz);
    const auto cz = static_cast<float>(ux * vy - uy * vx);
    for (const int v : {ia, ib, ic}) {
      sums[3 * v + 0] += cx;
      sums[3 * v + 1] += cy;
      sums[3 * v + 2] += cz;
    }
  }
}

}  // namespace

void add_face_area_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index begin,
                           Eigen::Index end, float* sums) {
  const double* x = V.col(0).data();
  const double* y = V.col(1).data();
  const double* z = V.col(2).data();
  accumulate<double>(F, begin, end, V.rows(), [&](int i, double* out) { out[0] = x[i], out[1] = y[i], out[2] = z[i]; },
                     sums);
}

void add_face_area_normals(std::span<const float> positions, const Eigen::MatrixX3i& F, Eigen::Index begin,
                           Eigen::Index end, float* sums) {
  const float* p = positions.data();
  accumulate<float>(F, begin, end, static_cast<Eigen::Index>(positions.size() / 3),
                    [&](int i, float* out) { out[0] = p[3 * i], out[1] = p[3 * i + 1], out[2] = p[3 * i + 2]; }, sums);
}

void normalize_vertex_normals(float* sums, const float* more_sums, Eigen::Index begin, Eigen::Index end) {
  for (Eigen::Index v = begin; v < end; ++v) {
    float* p = sums + 3 * v;
    if (more_sums) {
      for (int k = 0; k < 3; ++k) p[k] += more_sums[3 * v + k];
    }
    // The length in double: a float sum of squares overflows past ~1.8e19 (edges of ~4e9) and
    // underflows below ~1e-22, where the direction is still well defined.
    const double x = p[0], y = p[1], z = p[2];
    const double length = std::sqrt(x * x + y * y + z * z);
    if (!(length > 0.0) || !std::isfinite(length)) {
      p[0] = p[1] = p[2] = 0.0f;  // no area, or an infinite sum (times 0 it would be NaN)
      continue;
    }
    const double inverse = 1.0 / length;
    p[0] = static_cast<float>(x * inverse);
    p[1] = static_cast<float>(y * inverse);
    p[2] = static_cast<float>(z * inverse);
  }
}

void compute_vertex_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, std::span<float> normals) {
  std::fill_n(normals.begin(), 3 * V.rows(), 0.0f);
  add_face_area_normals(V, F, 0, F.rows(), normals.data());
  normalize_vertex_normals(normals.data(), nullptr, 0, V.rows());
}

void compute_vertex_normals(std::span<const float> positions, const Eigen::MatrixX3i& F, std::span<float> normals) {
  const auto num_vertices = static_cast<Eigen::Index>(positions.size() / 3);
  std::fill_n(normals.begin(), 3 * num_vertices, 0.0f);
  add_face_area_normals(positions, F, 0, F.rows(), normals.data());
  normalize_vertex_normals(normals.data(), nullptr, 0, num_vertices);
}

void pack_positions(const Eigen::MatrixX3d& V, Eigen::Index begin, Eigen::Index end, float* positions) {
  const double* x = V.col(0).data();
  const double* y = V.col(1).data();
  const double* z = V.col(2).data();
  for (Eigen::Index v = begin; v < end; ++v) {
    positions[3 * v + 0] = static_cast<float>(x[v]);
    positions[3 * v + 1] = static_cast<float>(y[v]);
    positions[3 * v + 2] = static_cast<float>(z[v]);
  }
}

void pack_positions(const Eigen::MatrixX3d& V, std::span<float> positions) {
  pack_positions(V, 0, V.rows(), positions.data());
}

}  // namespace arapedit
