#include "ui/gizmo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "geometry/errors.h"

namespace arapedit::ui {

namespace {

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool inside_convex(const Eigen::Vector2d& p, const std::array<Eigen::Vector2d, 4>& c) {
  int sign = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    const Eigen::Vector2d e = c[(i + 1) % 4] - c[i];
    const Eigen::Vector2d q = p - c[i];
    const double cross = e.x() * q.y() - e.y() * q.x();
    const int s = cross > 0.0 ? 1 : (cross < 0.0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return sign != 0;
}

/// The two in-plane directions of axis k's ring (right-handed: u × v = axis).
void ring_basis(const Eigen::Matrix3d& axes, int k, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  *u = axes.col((k + 1) % 3);
  *v = axes.col((k + 2) % 3);
}

double wrap_angle(double a) {
  while (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

constexpr GizmoPart kAxisParts[3] = {GizmoPart::axis_x, GizmoPart::axis_y, GizmoPart::axis_z};
constexpr GizmoPart kPlaneParts[3] = {GizmoPart::plane_yz, GizmoPart::plane_zx,
                                      GizmoPart::plane_xy};
constexpr GizmoPart kRingParts[3] = {GizmoPart::ring_x, GizmoPart::ring_y, GizmoPart::ring_z};

}  // namespace

const char* to_string(GizmoPart part) {
  switch (part) {
    case GizmoPart::none: return "none";
    case GizmoPart::axis_x: return "X axis";
    case GizmoPart::axis_y: return "Y axis";
    case GizmoPart::axis_z: return "Z axis";
    case GizmoPart::plane_yz: return "YZ plane";
    case GizmoPart::plane_zx: return "ZX plane";
    case GizmoPart::plane_xy: return "XY plane";
    case GizmoPart::screen: return "screen plane";
    case GizmoPart::ring_x: return "X ring";
    case GizmoPart::ring_y: return "Y ring";
    case GizmoPart::ring_z: return "Z ring";
    case GizmoPart::ring_view: return "view ring";
    case GizmoPart::trackball: return "trackball";
  }
  return "?";
}

int gizmo_part_axis(GizmoPart part) {
  for (int k = 0; k < 3; ++k) {
    if (part == kAxisParts[k] || part == kPlaneParts[k] || part == kRingParts[k]) return k;
  }
  return -1;
}

double snap_to_step(double value, double step) {
  if (!(step > 0.0) || !std::isfinite(step)) return value;  // round(v / inf) * inf would be NaN
  return std::round(value / step) * step;
}

GizmoLayout::GizmoLayout(const GizmoPose& pose, GizmoMode mode, const ScreenView& view,
                         const GizmoStyle& style)
    : mode_(mode), style_(style) {
  if (!pose.origin.allFinite() || !pose.axes.allFinite()) {
    throw InvalidInputError("gizmo: pose is not finite");
  }
  const ProjectedPoint c = view.project(pose.origin);
  if (!c.in_front) throw InvalidInputError("gizmo: pivot is behind the camera");
  center_ = c.pixel;
  world_size_ = style.radius * view.world_per_pixel(pose.origin);
  const double s = world_size_;
  const Eigen::Vector3d to_gizmo = view.view_direction_at(pose.origin);
  auto px = [&](const Eigen::Vector3d& p) { return view.project(p).pixel; };

  if (mode == GizmoMode::translate) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = pose.axes.col(k);
      Line line;
      line.part = kAxisParts[k];
      line.from = px(pose.origin + 0.16 * s * a);
      line.to = px(pose.origin + s * a);
      // An axis pointing at the camera shrinks to a dot: hide it rather than offer a handle
      // whose drag is ill-conditioned.
      line.visible = (line.to - center_).norm() > 0.2 * style.radius;
      axes_.push_back(line);

      Quad quad;
      quad.part = kPlaneParts[k];
      Eigen::Vector3d u, v;
      ring_basis(pose.axes, k, &u, &v);
      const double i = style.plane_inner * s, o = style.plane_outer * s;
      quad.corners = {px(pose.origin + i * u + i * v), px(pose.origin + o * u + i * v),
                      px(pose.origin + o * u + o * v), px(pose.origin + i * u + o * v)};
      quad.visible = std::abs(a.dot(to_gizmo)) > 0.2;
      planes_.push_back(quad);
    }
  } else {
    const int n = std::max(style.ring_segments, 8);
    for (int k = 0; k < 3; ++k) {
      Ring ring;
      ring.part = kRingParts[k];
      Eigen::Vector3d u, v;
      ring_basis(pose.axes, k, &u, &v);
      for (int i = 0; i < n; ++i) {
        const double theta = 2.0 * std::numbers::pi * i / n;
        const Eigen::Vector3d arm = s * (std::cos(theta) * u + std::sin(theta) * v);
        ring.points.push_back(px(pose.origin + arm));
        ring.front.push_back(arm.dot(to_gizmo) <= 0.05 * s);
      }
      rings_.push_back(std::move(ring));
    }
    view_ring_.part = GizmoPart::ring_view;
    const double r = style.view_ring_scale * style.radius;
    for (int i = 0; i < n; ++i) {
      const double theta = 2.0 * std::numbers::pi * i / n;
      view_ring_.points.push_back(center_ + r * Eigen::Vector2d(std::cos(theta), std::sin(theta)));
      view_ring_.front.push_back(true);
    }
  }
}

GizmoPart GizmoLayout::hit_test(const Eigen::Vector2d& mouse) const {
  const double tol = style_.pick_tolerance;
  const double to_center = (mouse - center_).norm();
  if (mode_ == GizmoMode::translate) {
    if (to_center <= style_.screen_handle) return GizmoPart::screen;
    GizmoPart best = GizmoPart::none;
    double best_distance = tol;
    for (const Line& line : axes_) {
      if (!line.visible) continue;
      const double d = distance_to_segment(mouse, line.from, line.to);
      if (d <= best_distance) {
        best_distance = d;
        best = line.part;
      }
    }
    if (best != GizmoPart::none) return best;
    for (const Quad& quad : planes_) {
      if (quad.visible && inside_convex(mouse, quad.corners)) return quad.part;
    }
    return GizmoPart::none;
  }
  GizmoPart best = GizmoPart::none;
  double best_distance = tol;
  for (const Ring& ring : rings_) {
    const std::size_t n = ring.points.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      if (!ring.front[i] || !ring.front[j]) continue;  // the far half is not grabbable
      const double d = distance_to_segment(mouse, ring.points[i], ring.points[j]);
      if (d <= best_distance) {
        best_distance = d;
        best = ring.part;
      }
    }
  }
  if (best != GizmoPart::none) return best;
  if (std::abs(to_center - style_.view_ring_scale * style_.radius) <= tol) {
    return GizmoPart::ring_view;
  }
  if (to_center < style_.radius) return GizmoPart::trackball;
  return GizmoPart::none;
}

GizmoDrag::GizmoDrag(GizmoPart part, const GizmoPose& pose, const ScreenView& view,
                     const Eigen::Vector2d& press, double radius)
    : part_(part), pose_(pose), view_(view), press_(press), last_mouse_(press),
      radius_(radius > 0.0 ? radius : GizmoStyle{}.radius) {
  if (part == GizmoPart::none) throw InvalidInputError("gizmo drag: no part under the cursor");
  center_px_ = view_.project(pose_.origin).pixel;
  const int k = gizmo_part_axis(part);
  switch (part) {
    case GizmoPart::axis_x:
    case GizmoPart::axis_y:
    case GizmoPart::axis_z: {
      bool ok = false;
      axis_start_ = axis_parameter(press, &ok);
      break;
    }
    case GizmoPart::plane_yz:
    case GizmoPart::plane_zx:
    case GizmoPart::plane_xy:
      if (!plane_point(press, pose_.axes.col(k), &plane_start_)) plane_start_ = pose_.origin;
      break;
    case GizmoPart::screen:
      if (!plane_point(press, view_.view_direction_at(pose_.origin), &plane_start_)) {
        plane_start_ = pose_.origin;
      }
      break;
    case GizmoPart::ring_x:
    case GizmoPart::ring_y:
    case GizmoPart::ring_z: {
      const Eigen::Vector3d a = pose_.axes.col(k);
      Eigen::Vector3d hit;
      ring_in_plane_ = std::abs(a.dot(view_.view_direction_at(pose_.origin))) > 0.2 &&
                       plane_point(press, a, &hit);
      if (ring_in_plane_) {
        last_arm_ = hit - pose_.origin;
      } else {
        // Seen edge-on, the ring is a line: rotate by dragging along its tangent at the
        // ring point nearest the press.
        Eigen::Vector3d u, v;
        ring_basis(pose_.axes, k, &u, &v);
        const double s = radius_ * view_.world_per_pixel(pose_.origin);
        double best = std::numeric_limits<double>::infinity();
        Eigen::Vector3d grab = pose_.origin + s * u;
        for (int i = 0; i < 72; ++i) {
          const double theta = 2.0 * std::numbers::pi * i / 72.0;
          const Eigen::Vector3d p = pose_.origin + s * (std::cos(theta) * u + std::sin(theta) * v);
          const double d = (view_.project(p).pixel - press).squaredNorm();
          if (d < best) {
            best = d;
            grab = p;
          }
        }
        const Eigen::Vector3d tangent = a.cross(grab - pose_.origin);
        const Eigen::Vector2d t_px =
            view_.project(grab + 0.01 * tangent).pixel - view_.project(grab).pixel;
        if (t_px.norm() > 1e-9) {
          ring_tangent_px_ = t_px.normalized();
        } else {
          // Orthographic and exactly edge-on: the tangent points at the camera. Turning then
          // moves the grabbed point along the ring's line on screen; use the radial direction,
          // signed as a perspective view would sign it (toward the viewer = outward).
          const Eigen::Vector2d radial = view_.project(grab).pixel - center_px_;
          const double sign = tangent.dot(-view_.view_direction_at(grab)) >= 0.0 ? 1.0 : -1.0;
          ring_tangent_px_ = radial.norm() > 1e-9 ? Eigen::Vector2d(sign * radial.normalized())
                                                  : Eigen::Vector2d::UnitX();
        }
      }
      break;
    }
    case GizmoPart::ring_view:
      last_screen_angle_ = screen_angle(press);
      break;
    case GizmoPart::trackball:
    case GizmoPart::none:
      break;
  }
}

double GizmoDrag::axis_parameter(const Eigen::Vector2d& mouse, bool* ok) const {
  // The point of the axis line closest to the mouse ray; exact under the cursor when the
  // cursor lies on the axis' projection.
  const Eigen::Vector3d a = pose_.axes.col(gizmo_part_axis(part_));
  const Ray ray = view_.ray_through_pixel(mouse);
  const double b = a.dot(ray.direction);
  const double denom = 1.0 - b * b;
  *ok = denom > 1e-6;
  if (!*ok) return axis_start_;
  const Eigen::Vector3d w0 = pose_.origin - ray.origin;
  return (b * ray.direction.dot(w0) - a.dot(w0)) / denom;
}

bool GizmoDrag::plane_point(const Eigen::Vector2d& mouse, const Eigen::Vector3d& normal,
                            Eigen::Vector3d* point) const {
  const Ray ray = view_.ray_through_pixel(mouse);
  const double denom = normal.dot(ray.direction);
  if (std::abs(denom) < 0.02) return false;  // edge-on: the hit would fly off to infinity
  const double t = normal.dot(pose_.origin - ray.origin) / denom;
  if (t < 0.0) return false;
  *point = ray.origin + t * ray.direction;
  return true;
}

double GizmoDrag::screen_angle(const Eigen::Vector2d& mouse) const {
  // Counter-clockwise on screen (pixel y points down, so flip it).
  return std::atan2(-(mouse.y() - center_px_.y()), mouse.x() - center_px_.x());
}

GizmoDelta GizmoDrag::update(const Eigen::Vector2d& mouse, const SnapSettings& snap) {
  GizmoDelta delta;
  const int k = gizmo_part_axis(part_);
  const double step = snap.enabled ? snap.translate_step : 0.0;
  const double angle_step = snap.enabled ? snap.angle_step : 0.0;
  switch (part_) {
    case GizmoPart::axis_x:
    case GizmoPart::axis_y:
    case GizmoPart::axis_z: {
      bool ok = false;
      const double s = axis_parameter(mouse, &ok);
      if (ok) translation_ = snap_to_step(s - axis_start_, step) * pose_.axes.col(k);
      delta.translation = translation_;
      break;
    }
    case GizmoPart::plane_yz:
    case GizmoPart::plane_zx:
    case GizmoPart::plane_xy:
    case GizmoPart::screen: {
      const Eigen::Vector3d normal = part_ == GizmoPart::screen
                                         ? view_.view_direction_at(pose_.origin)
                                         : Eigen::Vector3d(pose_.axes.col(k));
      Eigen::Vector3d p;
      if (plane_point(mouse, normal, &p)) {
        Eigen::Vector3d local = pose_.axes.transpose() * (p - plane_start_);
        for (int i = 0; i < 3; ++i) local[i] = snap_to_step(local[i], step);
        if (k >= 0) local[k] = 0.0;  // stay exactly in the plane
        translation_ = pose_.axes * local;
      }
      delta.translation = translation_;
      break;
    }
    case GizmoPart::ring_x:
    case GizmoPart::ring_y:
    case GizmoPart::ring_z: {
      const Eigen::Vector3d a = pose_.axes.col(k);
      if (ring_in_plane_) {
        Eigen::Vector3d hit;
        if (plane_point(mouse, a, &hit)) {
          const Eigen::Vector3d arm = hit - pose_.origin;
          const double tiny = 1e-9 * radius_ * view_.world_per_pixel(pose_.origin);
          if (arm.norm() > tiny && last_arm_.norm() > tiny) {
            angle_ += std::atan2(a.dot(last_arm_.cross(arm)), last_arm_.dot(arm));
            last_arm_ = arm;
          }
        }
      } else {
        angle_ = (mouse - press_).dot(ring_tangent_px_) / radius_;
      }
      delta.angle = snap_to_step(angle_, angle_step);
      delta.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(delta.angle, a));
      break;
    }
    case GizmoPart::ring_view: {
      const double phi = screen_angle(mouse);
      angle_ += wrap_angle(phi - last_screen_angle_);
      last_screen_angle_ = phi;
      delta.angle = snap_to_step(angle_, angle_step);
      // About the camera's axis (out of the screen), not the ray to the pivot: see ModalTransform.
      delta.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(delta.angle, -view_.forward()));
      break;
    }
    case GizmoPart::trackball: {
      const Eigen::Vector2d d = mouse - last_mouse_;
      if (d.norm() > 0.0) {
        // Dragging right turns the front surface right (about screen up); dragging down
        // turns it down (about screen right).
        const Eigen::Vector3d axis = (view_.up() * d.x() + view_.right() * d.y()).normalized();
        trackball_ = Eigen::Quaterniond(Eigen::AngleAxisd(d.norm() / radius_, axis)) * trackball_;
        trackball_.normalize();
      }
      Eigen::AngleAxisd aa(trackball_);
      aa.angle() = snap_to_step(aa.angle(), angle_step);
      delta.angle = aa.angle();
      delta.rotation = Eigen::Quaterniond(aa);
      break;
    }
    case GizmoPart::none:
      break;
  }
  last_mouse_ = mouse;
  return delta;
}

}  // namespace arapedit::ui
