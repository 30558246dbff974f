#include "geometry/mesh_normals.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace arapedit {
namespace {

/// Twice the triangle's area, along its normal: summed over faces it weights each by its area.
Eigen::RowVector3d area_normal(const Mesh& mesh, Eigen::Index f) {
  const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
  return (b - a).cross(c - a);
}

/// The direction of `sum`, or `fallback` (the file's normal) where the faces have no area.
Eigen::RowVector3d unit_or(const Eigen::RowVector3d& sum, const Eigen::RowVector3d& fallback) {
  const double length = sum.norm();
  return length > 0.0 && std::isfinite(length) ? Eigen::RowVector3d(sum / length) : fallback;
}

}  // namespace

void recompute_normals(Mesh& mesh) {
  if (mesh.N.rows() == 0 || mesh.F_normal.rows() != mesh.F.rows()) return;
  if (mesh.N.rows() == mesh.V.rows() && mesh.F_normal == mesh.F) {
    // Per-vertex normals (PLY, smooth OBJ): the same layout, each vertex's from its faces.
    Eigen::MatrixX3d sum = Eigen::MatrixX3d::Zero(mesh.V.rows(), 3);
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::RowVector3d face = area_normal(mesh, f);
      for (int k = 0; k < 3; ++k) sum.row(mesh.F(f, k)) += face;
    }
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) mesh.N.row(v) = unit_or(sum.row(v), mesh.N.row(v));
    return;
  }
  // One new normal per face whose corners share one index (flat shading), else one per (vertex,
  // index) pair: an exporter that writes each distinct normal once shares an index between
  // faces far apart, which must not be averaged together once the mesh bends.
  std::unordered_map<std::uint64_t, int> slot_of_pair;
  std::vector<Eigen::RowVector3d> sum, fallback;
  Eigen::MatrixX3i corner_slot(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::RowVector3d face = area_normal(mesh, f);
    const int n0 = mesh.F_normal(f, 0);
    if (n0 == mesh.F_normal(f, 1) && n0 == mesh.F_normal(f, 2)) {
      const int slot = static_cast<int>(sum.size());
      sum.push_back(face);
      fallback.push_back(mesh.N.row(n0));
      corner_slot.row(f).setConstant(slot);
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const auto key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(mesh.F(f, k))) << 32) |
                       static_cast<std::uint32_t>(mesh.F_normal(f, k));
      auto [it, added] = slot_of_pair.try_emplace(key, static_cast<int>(sum.size()));
      if (added) {
        sum.push_back(Eigen::RowVector3d::Zero());
        fallback.push_back(mesh.N.row(mesh.F_normal(f, k)));
      }
      sum[static_cast<std::size_t>(it->second)] += face;
      corner_slot(f, k) = it->second;
    }
  }
  Eigen::MatrixX3d normals(static_cast<Eigen::Index>(sum.size()), 3);
  for (std::size_t s = 0; s < sum.size(); ++s) normals.row(static_cast<Eigen::Index>(s)) = unit_or(sum[s], fallback[s]);
  mesh.N = std::move(normals);
  mesh.F_normal = std::move(corner_slot);
}

}  // namespace arapedit
