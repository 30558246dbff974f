#include "ui/camera_controller.h"

#include <algorithm>
#include <cmath>

namespace arapedit::ui {

ScreenView screen_view_of(const OrbitCamera& camera, int width, int height) {
  const double aspect = height > 0 ? static_cast<double>(width) / height : 1.0;
  return ScreenView(camera.view_matrix(), camera.projection_matrix(aspect), width, height);
}

void orbit_by_pixels(OrbitCamera& camera, const Eigen::Vector2d& delta_pixels) {
  camera.orbit(-delta_pixels.x() * kOrbitDegreesPerPixel, delta_pixels.y() * kOrbitDegreesPerPixel);
}

void zoom_toward(OrbitCamera& camera, const Eigen::Vector3d& anchor, double steps) {
  if (steps == 0.0 || !anchor.allFinite()) return;
  const double before = camera.distance;
  camera.dolly(std::pow(0.85, steps));
  const double factor = camera.distance / before;  // dolly may clamp
  // Scaling the eye and the target toward the anchor by the same factor keeps the view
  // direction and leaves the anchor at the same pixel.
  camera.target = anchor + factor * (camera.target - anchor);
}

void set_standard_view(OrbitCamera& camera, StandardView view) {
  switch (view) {
    case StandardView::front: camera.yaw_degrees = 0; camera.pitch_degrees = 0; break;
    case StandardView::back: camera.yaw_degrees = 180; camera.pitch_degrees = 0; break;
    case StandardView::right: camera.yaw_degrees = 90; camera.pitch_degrees = 0; break;
    case StandardView::left: camera.yaw_degrees = -90; camera.pitch_degrees = 0; break;
    case StandardView::top: camera.yaw_degrees = 0; camera.pitch_degrees = 89; break;
    case StandardView::bottom: camera.yaw_degrees = 0; camera.pitch_degrees = -89; break;
  }
}

BoundingBox bounding_box_of(const Eigen::MatrixX3d& V, const std::vector<int>& vertices) {
  if (vertices.empty()) return bounding_box(V);
  BoundingBox box;
  box.min = box.max = V.row(vertices.front()).transpose();
  for (int v : vertices) {
    box.min = box.min.cwiseMin(V.row(v).transpose());
    box.max = box.max.cwiseMax(V.row(v).transpose());
  }
  return box;
}

void frame_box(OrbitCamera& camera, const BoundingBox& box, double aspect) {
  BoundingBox b = box;
  if (b.diagonal() <= 1e-9 * std::max(1.0, camera.scene_radius)) {
    // A single vertex: frame a small neighbourhood instead of zooming in without bound.
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(0.05 * std::max(camera.scene_radius, 1e-6));
    b.min -= r;
    b.max += r;
  }
  const double keep_radius = camera.scene_radius;
  camera.frame(b, aspect > 0 ? aspect : 1.0);
  // The scene radius sets the clip planes: keep the whole mesh's, not the selection's.
  camera.scene_radius = std::max(keep_radius, camera.scene_radius);
}

SessionCamera to_session_camera(const OrbitCamera& camera) {
  SessionCamera c;
  c.target = camera.target;
  c.yaw_degrees = camera.yaw_degrees;
  c.pitch_degrees = camera.pitch_degrees;
  c.distance = camera.distance;
  c.fov_degrees = camera.fov_y_degrees;
  c.z_up = camera.up_axis == UpAxis::z;
  return c;
}

void apply_session_camera(const SessionCamera& saved, OrbitCamera& camera) {
  camera.target = saved.target;
  camera.yaw_degrees = saved.yaw_degrees;
  camera.pitch_degrees = std::clamp(saved.pitch_degrees, -89.0, 89.0);
  camera.distance = saved.distance > 0 ? saved.distance : camera.distance;
  camera.fov_y_degrees = saved.fov_degrees;
  camera.up_axis = saved.z_up ? UpAxis::z : UpAxis::y;
}

}  // namespace arapedit::ui
