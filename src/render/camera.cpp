#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "geometry/errors.h"

namespace arapedit {
namespace {

constexpr double kMaxPitch = 89.0;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// Horizontal reference axes for yaw = 0: `front` points from the target to the eye.
void reference_axes(UpAxis up, Eigen::Vector3d& front, Eigen::Vector3d& side) {
  side = Eigen::Vector3d::UnitX();
  front = up == UpAxis::y ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(0.0, -1.0, 0.0);
}

void require_viewport(int width, int height) {
  if (width <= 0 || height <= 0)
    throw InvalidInputError("camera: viewport " + std::to_string(width) + "x" + std::to_string(height) +
                            " is empty");
}

}  // namespace

Eigen::Matrix4d look_at_matrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-12) s = f.cross(Eigen::Vector3d::UnitX());  // up parallel to the view
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective_matrix(double fov_y, double aspect, double near_plane, double far_plane) {
  const double f = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  m(2, 3) = 2.0 * far_plane * near_plane / (near_plane - far_plane);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Vector3d OrbitCamera::world_up() const {
  return up_axis == UpAxis::y ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d OrbitCamera::eye_direction() const {
  Eigen::Vector3d front, side;
  reference_axes(up_axis, front, side);
  const double yaw = radians(yaw_degrees);
  const double pitch = radians(std::clamp(pitch_degrees, -kMaxPitch, kMaxPitch));
  return std::cos(pitch) * (std::cos(yaw) * front + std::sin(yaw) * side) + std::sin(pitch) * world_up();
}

Eigen::Vector3d OrbitCamera::right() const { return forward().cross(world_up()).normalized(); }

Eigen::Vector3d OrbitCamera::up() const { return right().cross(forward()); }

double OrbitCamera::near_plane() const {
  // Close enough to dolly inside the model, far enough to keep 24-bit depth precise.
  return std::max(distance - 2.0 * scene_radius, 0.01 * distance);
}

double OrbitCamera::far_plane() const { return distance + 10.0 * scene_radius; }

Eigen::Matrix4d OrbitCamera::view_matrix() const { return look_at_matrix(eye(), target, world_up()); }

Eigen::Matrix4d OrbitCamera::projection_matrix(double aspect) const {
  if (!(aspect > 0.0) || !std::isfinite(aspect))
    throw InvalidInputError("camera: aspect ratio " + std::to_string(aspect) + " is not positive");
  return perspective_matrix(radians(fov_y_degrees), aspect, near_plane(), far_plane());
}

OrbitCamera OrbitCamera::framing(const BoundingBox& box, double aspect, UpAxis up, double yaw_degrees,
                                 double pitch_degrees, double fill) {
  OrbitCamera camera;
  camera.up_axis = up;
  camera.yaw_degrees = yaw_degrees;
  camera.pitch_degrees = std::clamp(pitch_degrees, -kMaxPitch, kMaxPitch);
  camera.frame(box, aspect, fill);
  return camera;
}

void OrbitCamera::frame(const BoundingBox& box, double aspect, double fill) {
  if (!(aspect > 0.0) || !std::isfinite(aspect))
    throw InvalidInputError("camera: aspect ratio " + std::to_string(aspect) + " is not positive");
  if (!(fill > 0.0 && fill <= 1.0))
    throw InvalidInputError("camera: fill " + std::to_string(fill) + " is outside (0, 1]");
  if (!box.min.allFinite() || !box.max.allFinite())
    throw InvalidInputError("camera: the bounding box is not finite");
  target = box.center();
  scene_radius = std::max(0.5 * box.diagonal(), 1e-9);
  // Each corner at offset (x, y, z) in the camera frame (z towards the eye) needs
  // |x| ≤ fill·tan(fovx/2)·(d − z) and the same for y: solve for the smallest d.
  const double tan_y = fill * std::tan(0.5 * radians(fov_y_degrees));
  const double tan_x = tan_y * aspect;
  const Eigen::Vector3d r = right(), u = up(), e = eye_direction();
  double needed = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? box.max.x() : box.min.x(), (corner & 2) ? box.max.y() : box.min.y(),
                            (corner & 4) ? box.max.z() : box.min.z());
    const Eigen::Vector3d offset = p - target;
    const double z = offset.dot(e);
    needed = std::max({needed, z + std::abs(offset.dot(r)) / tan_x, z + std::abs(offset.dot(u)) / tan_y});
  }
  distance = std::max(needed, 1e-6 * scene_radius + 1e-12);
}

void OrbitCamera::frame_points(const Eigen::MatrixX3d& points, double aspect, double fill) {
  if (points.rows() == 0) return frame(BoundingBox{}, aspect, fill);
  if (!points.allFinite()) throw InvalidInputError("camera: a point to frame is not finite");
  frame(bounding_box(points), aspect, fill);  // validates; sets scene_radius and a first target
  const double tan_y = fill * std::tan(0.5 * radians(fov_y_degrees));
  const double tan_x = tan_y * aspect;
  const Eigen::Vector3d r = right(), u = up(), e = eye_direction();
  // Smallest distance for the current target (same bound as frame, over the points).
  auto fit_distance = [&] {
    double needed = 0.0;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Eigen::Vector3d offset = points.row(i).transpose() - target;
      const double z = offset.dot(e);
      needed = std::max({needed, z + std::abs(offset.dot(r)) / tan_x, z + std::abs(offset.dot(u)) / tan_y});
    }
    return std::max(needed, 1e-6 * scene_radius + 1e-12);
  };
  for (int pass = 0; pass < 2; ++pass) {
    distance = fit_distance();
    // Centre the projected extent: shift the target by the mid-point of the slopes.
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (Eigen::Index i = 0; i < points.rows(); ++i) {
      const Eigen::Vector3d offset = points.row(i).transpose() - target;
      const double depth = distance - offset.dot(e);
      const double sx = offset.dot(r) / depth, sy = offset.dot(u) / depth;
      lo_x = std::min(lo_x, sx), hi_x = std::max(hi_x, sx);
      lo_y = std::min(lo_y, sy), hi_y = std::max(hi_y, sy);
    }
    target += distance * (0.5 * (lo_x + hi_x) * r + 0.5 * (lo_y + hi_y) * u);
  }
  distance = fit_distance();
}

Ray OrbitCamera::ray_through_pixel(const Eigen::Vector2d& pixel, int width, int height) const {
  require_viewport(width, height);
  const double aspect = static_cast<double>(width) / height;
  const double ndc_x = 2.0 * pixel.x() / width - 1.0;
  const double ndc_y = 1.0 - 2.0 * pixel.y() / height;
  const double tan_y = std::tan(0.5 * radians(fov_y_degrees));
  Ray ray;
  ray.origin = eye();
  ray.direction = (forward() + ndc_x * tan_y * aspect * right() + ndc_y * tan_y * up()).normalized();
  return ray;
}

Eigen::Vector3d OrbitCamera::project_to_pixel(const Eigen::Vector3d& world, int width, int height) const {
  require_viewport(width, height);
  const Eigen::Matrix4d pv = projection_matrix(static_cast<double>(width) / height) * view_matrix();
  const Eigen::Vector4d clip = pv * world.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {0.5 * (ndc.x() + 1.0) * width, 0.5 * (1.0 - ndc.y()) * height, ndc.z()};
}

bool OrbitCamera::in_front(const Eigen::Vector3d& world) const { return (world - eye()).dot(forward()) > 0.0; }

void OrbitCamera::orbit(double delta_yaw_degrees, double delta_pitch_degrees) {
  yaw_degrees = std::remainder(yaw_degrees + delta_yaw_degrees, 360.0);
  pitch_degrees = std::clamp(pitch_degrees + delta_pitch_degrees, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::dolly(double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) return;
  distance = std::clamp(distance * factor, 1e-3 * scene_radius, 1e3 * scene_radius);
}

void OrbitCamera::pan(double dx_pixels, double dy_pixels, int width, int height) {
  require_viewport(width, height);
  // World size of one pixel at the target's depth.
  const double per_pixel = 2.0 * distance * std::tan(0.5 * radians(fov_y_degrees)) / height;
  target += per_pixel * (-dx_pixels * right() + dy_pixels * up());
}

std::string camera_reach_problem(const OrbitCamera& camera, const BoundingBox& drawn) {
  constexpr double kReach = 1e6;  // mesh sizes
  const double size = drawn.diagonal();
  if (!(size > 0.0)) return {};
  char text[200];
  if (!(camera.distance <= kReach * size) || !(camera.distance >= size / kReach)) {
    std::snprintf(text, sizeof text, "distance %.6g is outside [1e-6, 1e6] times the mesh's size (%.6g)",
                  camera.distance, size);
    return text;
  }
  const double off = diagonal_length(camera.target - drawn.center());  // no overflow for a target at 1e300
  if (!(off <= kReach * size)) {
    std::snprintf(text, sizeof text, "target is %.6g from the mesh's centre, over a million times its size (%.6g)", off,
                  size);
    return text;
  }
  return {};
}

}  // namespace arapedit
