#include "ui/picking.h"

#include <limits>

#include "geometry/mesh.h"
#include "geometry/vertex_normals.h"

namespace arapedit::ui {

std::optional<SurfacePick> pick_surface(const TriangleBvh& bvh, const Ray& ray,
                                        FaceFilter filter) {
  const auto hit = bvh.closest_hit(ray, filter);
  if (!hit) return std::nullopt;
  const Eigen::MatrixX3d& V = bvh.positions();
  const Eigen::MatrixX3i& F = bvh.faces();
  SurfacePick pick;
  pick.face = hit->face;
  pick.t = hit->t;
  pick.point = ray.origin + hit->t * ray.direction;
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 3; ++j) {
    const int v = F(hit->face, j);
    const double d = (V.row(v).transpose() - pick.point).squaredNorm();
    if (d < best) {
      best = d;
      pick.vertex = v;
    }
  }
  return pick;
}

VertexVisibility::VertexVisibility(const TriangleBvh& bvh)
    : bvh_(&bvh), normals_(static_cast<std::size_t>(3 * bvh.positions().rows())) {
  compute_vertex_normals(bvh.positions(), bvh.faces(), normals_);
  epsilon_ = 1e-5 * std::max(bounding_box(bvh.positions()).diagonal(), 1e-12);
}

bool VertexVisibility::visible(int vertex, const ScreenView& view) const {
  const Eigen::Vector3d p = bvh_->positions().row(vertex).transpose();
  const Eigen::Vector3d to_vertex = view.view_direction_at(p);
  const float* n = normals_.data() + 3 * vertex;
  if (n[0] * to_vertex.x() + n[1] * to_vertex.y() + n[2] * to_vertex.z() >= 0.0) return false;  // faces away (or isolated)
  Ray ray;
  double distance = 0.0;
  if (view.orthographic()) {
    // Occluders lie between the camera's plane and the vertex.
    distance = (p - view.eye()).dot(view.forward());
    if (distance <= 0.0) return false;
    ray.origin = p - distance * to_vertex;
  } else {
    ray.origin = view.eye();
    distance = (p - view.eye()).norm();
  }
  ray.direction = to_vertex;
  return !bvh_->any_hit(ray, FaceFilter::any, 0.0, distance - epsilon_);
}

}  // namespace arapedit::ui
