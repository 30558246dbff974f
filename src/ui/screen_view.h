#pragma once
// ScreenView: the projection of one rendered frame, as the UI needs it for picking, selection
// and gizmos — world point → pixel, pixel → ray, pixels → world length. It is a plain copy of
// the camera's matrices, so the UI math needs no GL and no camera class.
//
// Pixel convention: origin at the viewport's top-left corner, x right, y down (the mouse's
// and ImGui's convention). Matrices follow OpenGL: clip = projection · view · world, NDC z in
// [-1, 1]. Perspective and orthographic projections are both handled.
// Thread-safety: immutable after construction; safe to share between threads.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace arapedit::ui {

/// A half-line origin + t·direction, t ≥ 0; `direction` has unit length.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

/// A projected point: pixel position, NDC depth, and whether it lies in front of the camera.
struct ProjectedPoint {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double depth = 0.0;     ///< NDC z in [-1, 1] for points between the clip planes
  bool in_front = false;  ///< clip w > 0 (perspective) — behind-camera points are meaningless
};

class ScreenView {
 public:
  ScreenView() = default;
  /// `view` maps world to eye space, `projection` eye to clip space; width × height pixels.
  /// \throw InvalidInputError if the viewport is empty or projection·view is not invertible.
  ScreenView(const Eigen::Matrix4d& view, const Eigen::Matrix4d& projection, double width,
             double height);

  [[nodiscard]] ProjectedPoint project(const Eigen::Vector3d& world) const;
  /// The ray from the near plane through `pixel` (for a perspective camera it starts near the eye).
  [[nodiscard]] Ray ray_through_pixel(const Eigen::Vector2d& pixel) const;
  /// The world point at `pixel` on the plane through `anchor` facing the camera.
  [[nodiscard]] Eigen::Vector3d unproject_at_depth_of(const Eigen::Vector2d& pixel,
                                                      const Eigen::Vector3d& anchor) const;

  /// World length of one pixel at the depth of `at` (constant-size gizmos, pick tolerances).
  [[nodiscard]] double world_per_pixel(const Eigen::Vector3d& at) const;
  /// Unit direction along which the camera looks at `at` (constant for orthographic views).
  [[nodiscard]] Eigen::Vector3d view_direction_at(const Eigen::Vector3d& at) const;

  [[nodiscard]] Eigen::Vector3d eye() const { return eye_; }          ///< camera position
  [[nodiscard]] Eigen::Vector3d forward() const { return forward_; }  ///< unit, into the screen
  [[nodiscard]] Eigen::Vector3d right() const { return right_; }      ///< unit, screen +x
  [[nodiscard]] Eigen::Vector3d up() const { return up_; }            ///< unit, screen −y
  [[nodiscard]] bool orthographic() const { return orthographic_; }
  [[nodiscard]] double width() const { return width_; }
  [[nodiscard]] double height() const { return height_; }
  [[nodiscard]] const Eigen::Matrix4d& view_matrix() const { return view_; }
  [[nodiscard]] const Eigen::Matrix4d& projection_matrix() const { return projection_; }

 private:
  [[nodiscard]] Eigen::Vector3d unproject_ndc(double x, double y, double z) const;

  Eigen::Matrix4d view_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d view_projection_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d inverse_view_projection_ = Eigen::Matrix4d::Identity();
  Eigen::Vector3d eye_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward_ = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d right_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitY();
  double width_ = 1.0, height_ = 1.0;
  bool orthographic_ = true;
};

// Look-at and perspective matrices: render/camera.h (look_at_matrix, perspective_matrix).
/// OpenGL orthographic projection of the box [l,r]×[b,t]×[−near,−far] in eye space.
Eigen::Matrix4d orthographic(double left, double right, double bottom, double top, double near,
                             double far);

}  // namespace arapedit::ui
