#include "ui/screen_view.h"

#include <cmath>
#include <string>

#include <Eigen/LU>

#include "geometry/errors.h"

namespace arapedit::ui {

ScreenView::ScreenView(const Eigen::Matrix4d& view, const Eigen::Matrix4d& projection,
                       double width, double height)
    : view_(view), projection_(projection), width_(width), height_(height) {
  if (!(width > 0.0) || !(height > 0.0)) {
    throw InvalidInputError("ScreenView: viewport must be non-empty, got " +
                            std::to_string(width) + "x" + std::to_string(height));
  }
  view_projection_ = projection_ * view_;
  bool invertible = false;
  double determinant = 0.0;
  view_projection_.computeInverseAndDetWithCheck(inverse_view_projection_, determinant,
                                                 invertible, 0.0);
  if (!invertible || !inverse_view_projection_.allFinite()) {
    throw InvalidInputError("ScreenView: projection * view is not invertible");
  }
  const Eigen::Matrix4d inverse_view = view_.inverse();
  eye_ = inverse_view.block<3, 1>(0, 3);
  right_ = inverse_view.block<3, 1>(0, 0).normalized();
  up_ = inverse_view.block<3, 1>(0, 1).normalized();
  forward_ = -inverse_view.block<3, 1>(0, 2).normalized();
  // An orthographic projection leaves clip w = 1 for every point.
  orthographic_ = projection_(3, 3) == 1.0 && projection_(3, 2) == 0.0;
}

ProjectedPoint ScreenView::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector4d clip = view_projection_ * world.homogeneous();
  ProjectedPoint out;
  out.in_front = clip.w() > 1e-12;
  const double w = out.in_front ? clip.w() : 1e-12;
  const double x_ndc = clip.x() / w, y_ndc = clip.y() / w;
  out.depth = clip.z() / w;
  out.pixel = {(x_ndc + 1.0) * 0.5 * width_, (1.0 - y_ndc) * 0.5 * height_};
  return out;
}

Eigen::Vector3d ScreenView::unproject_ndc(double x, double y, double z) const {
  const Eigen::Vector4d p = inverse_view_projection_ * Eigen::Vector4d(x, y, z, 1.0);
  return p.head<3>() / p.w();
}

Ray ScreenView::ray_through_pixel(const Eigen::Vector2d& pixel) const {
  const double x = 2.0 * pixel.x() / width_ - 1.0;
  const double y = 1.0 - 2.0 * pixel.y() / height_;
  const Eigen::Vector3d near_point = unproject_ndc(x, y, -1.0);
  const Eigen::Vector3d far_point = unproject_ndc(x, y, 1.0);
  Ray ray;
  ray.origin = near_point;
  ray.direction = (far_point - near_point).normalized();
  return ray;
}

Eigen::Vector3d ScreenView::unproject_at_depth_of(const Eigen::Vector2d& pixel,
                                                  const Eigen::Vector3d& anchor) const {
  const Ray ray = ray_through_pixel(pixel);
  // Intersect with the plane through `anchor` perpendicular to the viewing direction.
  const double denom = ray.direction.dot(forward_);
  if (std::abs(denom) < 1e-12) return anchor;
  const double t = (anchor - ray.origin).dot(forward_) / denom;
  return ray.origin + t * ray.direction;
}

double ScreenView::world_per_pixel(const Eigen::Vector3d& at) const {
  const ProjectedPoint p = project(at);
  const Eigen::Vector3d a = unproject_at_depth_of(p.pixel, at);
  const Eigen::Vector3d b = unproject_at_depth_of(p.pixel + Eigen::Vector2d(1.0, 0.0), at);
  return (b - a).norm();
}

Eigen::Vector3d ScreenView::view_direction_at(const Eigen::Vector3d& at) const {
  if (orthographic_) return forward_;
  const Eigen::Vector3d d = at - eye_;
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector3d(d / n) : forward_;
}

Eigen::Matrix4d orthographic(double left, double right, double bottom, double top, double near,
                             double far) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2.0 / (right - left);
  m(1, 1) = 2.0 / (top - bottom);
  m(2, 2) = -2.0 / (far - near);
  m(0, 3) = -(right + left) / (right - left);
  m(1, 3) = -(top + bottom) / (top - bottom);
  m(2, 3) = -(far + near) / (far - near);
  return m;
}

}  // namespace arapedit::ui
