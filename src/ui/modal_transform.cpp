#include "ui/modal_transform.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "geometry/errors.h"

namespace arapedit::ui {

namespace {
constexpr const char* kAxisNames[3] = {"X", "Y", "Z"};
}  // namespace

ModalTransform::ModalTransform(ModalKind kind, const GizmoPose& pose, const ScreenView& view,
                               const Eigen::Vector2d& mouse_start)
    : kind_(kind), pose_(pose), view_(view), start_(mouse_start) {
  center_px_ = view_.project(pose_.origin).pixel;
}

void ModalTransform::toggle_axis(int axis) {
  if (axis < 0 || axis > 2) throw InvalidInputError("modal transform: axis must be 0, 1 or 2");
  if (axis_ != axis) {
    axis_ = axis;
    local_ = false;
  } else if (!local_) {
    local_ = true;
  } else {
    axis_ = -1;
    local_ = false;
  }
}

void ModalTransform::type_character(char c) {
  if (c == '-') {
    negative_ = !negative_;
  } else if ((c >= '0' && c <= '9') || (c == '.' && digits_.find('.') == std::string::npos)) {
    if (digits_.size() < 24) digits_ += c;
  }
}

void ModalTransform::erase_character() {
  if (!digits_.empty()) {
    digits_.pop_back();
  } else {
    negative_ = false;
  }
}

std::string ModalTransform::typed() const { return (negative_ ? "-" : "") + digits_; }

bool ModalTransform::has_typed_value() const { return digits_.find_first_of("0123456789") != std::string::npos; }

double ModalTransform::typed_value() const {
  const double magnitude = std::strtod(digits_.c_str(), nullptr);  // digits and one '.' only
  return negative_ ? -magnitude : magnitude;
}

Eigen::Vector3d ModalTransform::axis_direction() const {
  if (axis_ < 0) return Eigen::Vector3d::Zero();
  return local_ ? Eigen::Vector3d(pose_.axes.col(axis_)) : Eigen::Vector3d::Unit(axis_);
}

GizmoDelta ModalTransform::update(const Eigen::Vector2d& mouse, const SnapSettings& snap) const {
  GizmoDelta delta;
  const double step = snap.enabled ? snap.translate_step : 0.0;
  if (has_typed_value() && kind_ == ModalKind::grab) {
    delta.translation = typed_value() * (axis_ >= 0 ? axis_direction() : Eigen::Vector3d::UnitX());
    return delta;
  }
  if (negative_ && !has_typed_value()) {  // '-' alone flips what the mouse does, as in Blender
    ModalTransform unsigned_copy = *this;
    unsigned_copy.negative_ = false;
    delta = unsigned_copy.update(mouse, snap);
    delta.translation = -delta.translation;
    delta.angle = -delta.angle;
    delta.rotation = delta.rotation.conjugate();
    return delta;
  }
  if (kind_ == ModalKind::grab) {
    if (axis_ < 0) {
      // Free grab: the pivot follows the cursor in the plane facing the camera.
      Eigen::Vector3d d = view_.unproject_at_depth_of(mouse, pose_.origin) -
                          view_.unproject_at_depth_of(start_, pose_.origin);
      for (int i = 0; i < 3; ++i) d[i] = snap_to_step(d[i], step);
      delta.translation = d;
      return delta;
    }
    // Constrained: the mouse motion projected on the axis' screen direction.
    const Eigen::Vector3d a = axis_direction();
    const double probe = 100.0 * view_.world_per_pixel(pose_.origin);
    const Eigen::Vector2d a_px =
        view_.project(pose_.origin + probe * a).pixel - view_.project(pose_.origin).pixel;
    const double len2 = a_px.squaredNorm();
    if (len2 < 1e-6) return delta;  // axis points at the camera: no usable direction
    const double s = (mouse - start_).dot(a_px) / len2 * probe;
    delta.translation = snap_to_step(s, step) * a;
    return delta;
  }
  // Rotate: the angle the cursor sweeps around the pivot on screen.
  auto angle_of = [&](const Eigen::Vector2d& p) {
    return std::atan2(-(p.y() - center_px_.y()), p.x() - center_px_.x());
  };
  double angle = angle_of(mouse) - angle_of(start_);
  while (angle > std::numbers::pi) angle -= 2.0 * std::numbers::pi;
  while (angle < -std::numbers::pi) angle += 2.0 * std::numbers::pi;
  // The view axis is the camera's own (out of the screen), as in Blender, not the ray to the
  // pivot: in the front view a pivot off the screen's centre had tilted a typed 90° by 10°.
  Eigen::Vector3d axis = -view_.forward();
  if (axis_ >= 0) {
    axis = axis_direction();
    // Keep the on-screen sense: counter-clockwise cursor motion turns the mesh counter-clockwise,
    // judged along the ray to the pivot (where the ring the user sees is).
    if (axis.dot(-view_.view_direction_at(pose_.origin)) < 0.0) angle = -angle;
  }
  delta.angle = snap_to_step(angle, snap.enabled ? snap.angle_step : 0.0);
  // A typed angle is about the axis by the right-hand rule (the view axis: counter-clockwise).
  if (has_typed_value()) delta.angle = typed_value() * std::numbers::pi / 180.0;
  delta.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(delta.angle, axis));
  return delta;
}

std::string ModalTransform::describe(const GizmoDelta& delta) const {
  std::string what = kind_ == ModalKind::grab ? "Grab" : "Rotate";
  if (axis_ >= 0) {
    what += std::string(kind_ == ModalKind::grab ? " along " : " about ") + kAxisNames[axis_] +
            (local_ ? " (local)" : " (world)");
  } else if (has_typed_value()) {
    // A typed amount with no axis picked goes along world X, or about the view axis: said, as
    // the axis is when one is picked.
    what += kind_ == ModalKind::grab ? " along X (world)" : " about the view axis";
  }
  char buffer[128];
  if (has_typed_value() || negative_) {
    std::snprintf(buffer, sizeof buffer, ": %s%s (typed; Backspace edits)", typed().c_str(),
                  kind_ == ModalKind::grab ? "" : " deg");
  } else if (kind_ == ModalKind::grab) {
    // Rounding leaves ~1e-16 in the components a local axis does not move along: shown as 0.
    Eigen::Vector3d t = delta.translation;
    const double largest = t.cwiseAbs().maxCoeff();
    for (int c = 0; c < 3; ++c)
      if (std::abs(t[c]) <= 1e-12 * largest) t[c] = 0.0;
    std::snprintf(buffer, sizeof buffer, ": %.4g %.4g %.4g", t.x(), t.y(), t.z());
  } else {
    std::snprintf(buffer, sizeof buffer, ": %.1f deg", delta.angle * 180.0 / std::numbers::pi);
  }
  return what + buffer + "   (X/Y/Z axis, type a number, Ctrl snap, Enter confirm, Esc cancel)";
}

}  // namespace arapedit::ui
