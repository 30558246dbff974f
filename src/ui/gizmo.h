#pragma once
// The transform gizmo, as math only (drawing is the app's job, from the screen-space layout):
//  - GizmoLayout: where the parts of a gizmo at a pose appear on screen, at a constant size
//    in pixels, and which part lies under the cursor (hover / press).
//  - GizmoDrag: the transform a drag of one part produces — translation along an axis, in a
//    plane or in the screen plane; rotation about an axis, about the view axis, or free
//    (trackball) — with optional snapping (grid steps, angle steps).
// Rotations are about the pose's origin (the group's pivot).
// Thread-safety: value types without shared state; reentrant.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ui/screen_view.h"

namespace arapedit::ui {

enum class GizmoMode { translate, rotate };
enum class GizmoSpace { world, local };

enum class GizmoPart {
  none,
  axis_x, axis_y, axis_z,        ///< translate along one axis
  plane_yz, plane_zx, plane_xy,  ///< translate in the plane normal to x, y, z
  screen,                        ///< translate in the plane facing the camera
  ring_x, ring_y, ring_z,        ///< rotate about one axis
  ring_view,                     ///< rotate about the viewing direction
  trackball,                     ///< free rotation
};
const char* to_string(GizmoPart part);
/// 0, 1, 2 for parts tied to the x, y, z axis (axis, plane normal, ring), −1 otherwise.
int gizmo_part_axis(GizmoPart part);

/// Where the gizmo sits: origin (pivot) and its frame (orthonormal columns: x, y, z axes).
struct GizmoPose {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

/// Sizes in pixels; the gizmo keeps them whatever the zoom.
struct GizmoStyle {
  double radius = 90.0;          ///< axis length / ring radius
  double pick_tolerance = 7.0;   ///< how close to a line the cursor must be
  double screen_handle = 9.0;    ///< radius of the centre (screen-plane) handle
  double plane_inner = 0.28, plane_outer = 0.46;  ///< plane squares, fractions of radius
  double view_ring_scale = 1.2;  ///< view-axis ring radius / radius
  int ring_segments = 72;
};

/// Snapping while Ctrl is held.
struct SnapSettings {
  bool enabled = false;
  double translate_step = 0.1;          ///< world units (along each gizmo axis)
  double angle_step = 0.2617993877991494;  ///< radians (15°)
};

/// The transform produced by a drag: p ↦ rotation·(p − origin) + origin + translation.
struct GizmoDelta {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double angle = 0.0;  ///< signed rotation angle in radians (about the rotation's axis)
};

class GizmoLayout {
 public:
  struct Line {
    GizmoPart part = GizmoPart::none;
    Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();
    bool visible = true;  ///< false when the axis points almost at the camera
  };
  struct Quad {
    GizmoPart part = GizmoPart::none;
    std::array<Eigen::Vector2d, 4> corners;
    bool visible = true;
  };
  struct Ring {
    GizmoPart part = GizmoPart::none;
    std::vector<Eigen::Vector2d> points;  ///< closed polyline
    std::vector<bool> front;              ///< per point: on the half facing the camera
  };

  /// \throw InvalidInputError if the pose's origin is behind the camera or not finite.
  GizmoLayout(const GizmoPose& pose, GizmoMode mode, const ScreenView& view,
              const GizmoStyle& style = {});

  /// The part under `mouse` (pixels), or none. Priority: centre, axes, planes, rings, view
  /// ring, trackball.
  [[nodiscard]] GizmoPart hit_test(const Eigen::Vector2d& mouse) const;

  [[nodiscard]] GizmoMode mode() const { return mode_; }
  [[nodiscard]] const Eigen::Vector2d& center() const { return center_; }
  [[nodiscard]] double world_size() const { return world_size_; }  ///< world length of `radius`
  [[nodiscard]] const GizmoStyle& style() const { return style_; }
  [[nodiscard]] const std::vector<Line>& axes() const { return axes_; }
  [[nodiscard]] const std::vector<Quad>& planes() const { return planes_; }
  [[nodiscard]] const std::vector<Ring>& rings() const { return rings_; }  ///< x, y, z rings
  [[nodiscard]] const Ring& view_ring() const { return view_ring_; }

 private:
  GizmoMode mode_;
  GizmoStyle style_;
  Eigen::Vector2d center_;
  double world_size_ = 0.0;
  std::vector<Line> axes_;
  std::vector<Quad> planes_;
  std::vector<Ring> rings_;
  Ring view_ring_;
};

/// One drag of a gizmo part, from the press to the release. The camera does not move during
/// a drag, so the view is fixed at the press.
class GizmoDrag {
 public:
  /// `radius` is the gizmo radius in pixels (used by the trackball and edge-on rings).
  /// \throw InvalidInputError for GizmoPart::none.
  GizmoDrag(GizmoPart part, const GizmoPose& pose, const ScreenView& view,
            const Eigen::Vector2d& press, double radius = GizmoStyle{}.radius);

  /// The total transform from the press to `mouse`. Call with successive mouse positions:
  /// rotations accumulate their angle so they can exceed half a turn.
  GizmoDelta update(const Eigen::Vector2d& mouse, const SnapSettings& snap = {});

  [[nodiscard]] GizmoPart part() const { return part_; }
  [[nodiscard]] const GizmoPose& pose() const { return pose_; }

 private:
  [[nodiscard]] double axis_parameter(const Eigen::Vector2d& mouse, bool* ok) const;
  [[nodiscard]] bool plane_point(const Eigen::Vector2d& mouse, const Eigen::Vector3d& normal,
                                 Eigen::Vector3d* point) const;
  [[nodiscard]] double screen_angle(const Eigen::Vector2d& mouse) const;

  GizmoPart part_;
  GizmoPose pose_;
  ScreenView view_;
  Eigen::Vector2d press_, last_mouse_;
  Eigen::Vector2d center_px_;
  double radius_ = 90.0;
  // Translation state
  double axis_start_ = 0.0;
  Eigen::Vector3d plane_start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
  // Rotation state
  bool ring_in_plane_ = true;         ///< ring seen obliquely: angle from the ray-plane hit
  Eigen::Vector3d last_arm_ = Eigen::Vector3d::Zero();  ///< previous hit − origin, in the plane
  Eigen::Vector2d ring_tangent_px_ = Eigen::Vector2d::UnitX();  ///< edge-on rings: drag direction
  double last_screen_angle_ = 0.0;
  double angle_ = 0.0;
  Eigen::Quaterniond trackball_ = Eigen::Quaterniond::Identity();
};

/// Rounds `value` to the nearest multiple of `step` (unchanged when step ≤ 0).
double snap_to_step(double value, double step);

}  // namespace arapedit::ui
