#pragma once
// OrbitCamera: a perspective camera orbiting a target point — target, distance, yaw (about the
// world up axis), pitch (elevation) and vertical field of view — with the matrices the renderer
// needs and the pixel ↔ world mappings the editor needs for picking.
//
// Conventions: world up is +Y (default) or +Z. At yaw = pitch = 0 the eye looks at the target
// from +Z (Y-up) or from −Y (Z-up), i.e. a front view; positive yaw swings the eye towards +X,
// positive pitch raises it. Pixels: origin at the top-left corner of the viewport, x right,
// y down, pixel centres at half-integers. Matrices follow OpenGL: clip = P · V · world, NDC z
// in [−1, 1].
// Thread-safety: a plain value type; const members are safe to call concurrently.
#include <string>

#include <Eigen/Core>

#include "geometry/mesh.h"

namespace arapedit {

enum class UpAxis { y, z };

/// A half-line origin + t·direction (t ≥ 0); `direction` is unit length.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();
};

class OrbitCamera {
 public:
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance = 3.0;        ///< eye-to-target, > 0
  double yaw_degrees = 0.0;
  double pitch_degrees = 0.0;   ///< kept within ±89 (see orbit)
  double fov_y_degrees = 30.0;  ///< vertical field of view, in (0, 180)
  UpAxis up_axis = UpAxis::y;
  double scene_radius = 1.0;    ///< size of what is shown; sets the near/far planes

  /// The default 3/4 view of the brief: yaw 35°, pitch 20°.
  static constexpr double kDefaultYaw = 35.0, kDefaultPitch = 20.0;

  /// A camera looking at `box` from (yaw, pitch), at the smallest distance at which all eight
  /// corners fit inside `fill` (0 < fill ≤ 1) of the viewport of aspect `aspect` (width/height).
  /// \throw InvalidInputError for non-positive aspect, fill outside (0,1] or a non-finite box.
  static OrbitCamera framing(const BoundingBox& box, double aspect, UpAxis up = UpAxis::y,
                             double yaw_degrees = kDefaultYaw, double pitch_degrees = kDefaultPitch,
                             double fill = 0.85);
  /// Re-frames `box` keeping the current yaw, pitch, fov and up axis.
  void frame(const BoundingBox& box, double aspect, double fill = 0.85);
  /// Re-frames the points themselves (#P×3), tighter than their box: the target moves so the
  /// projected points are centred, and the distance is the smallest at which all of them fit
  /// inside `fill` of the viewport. O(#P). Keeps yaw, pitch, fov and up axis.
  /// \throw InvalidInputError as frame, or for non-finite points.
  void frame_points(const Eigen::MatrixX3d& points, double aspect, double fill = 0.8);

  [[nodiscard]] Eigen::Vector3d world_up() const;
  /// Unit vector from the target towards the eye.
  [[nodiscard]] Eigen::Vector3d eye_direction() const;
  [[nodiscard]] Eigen::Vector3d eye() const { return target + distance * eye_direction(); }
  /// Screen axes in world space: right (+x on screen), up (−y in pixels), forward (into it).
  [[nodiscard]] Eigen::Vector3d right() const;
  [[nodiscard]] Eigen::Vector3d up() const;
  [[nodiscard]] Eigen::Vector3d forward() const { return -eye_direction(); }

  [[nodiscard]] double near_plane() const;
  [[nodiscard]] double far_plane() const;
  [[nodiscard]] Eigen::Matrix4d view_matrix() const;
  /// \throw InvalidInputError for non-positive aspect.
  [[nodiscard]] Eigen::Matrix4d projection_matrix(double aspect) const;

  /// The ray from the eye through the pixel position `pixel` of a width × height viewport.
  /// \throw InvalidInputError for an empty viewport.
  [[nodiscard]] Ray ray_through_pixel(const Eigen::Vector2d& pixel, int width, int height) const;
  /// (pixel x, pixel y, NDC depth) of a world point; depth > 1 or < −1 is outside the planes,
  /// and a point behind the eye gives a non-finite or mirrored result (check in_front).
  [[nodiscard]] Eigen::Vector3d project_to_pixel(const Eigen::Vector3d& world, int width,
                                                 int height) const;
  /// True when `world` is in front of the eye (positive depth along forward()).
  [[nodiscard]] bool in_front(const Eigen::Vector3d& world) const;

  // Interaction, for the editor.
  /// Adds to yaw and pitch (degrees); pitch is clamped to ±89 so the view never flips.
  void orbit(double delta_yaw_degrees, double delta_pitch_degrees);
  /// distance *= factor (factor > 0), kept within [1e-3, 1e3] × scene_radius.
  void dolly(double factor);
  /// Moves the target so the scene follows a mouse drag of (dx, dy) pixels at target depth.
  void pan(double dx_pixels, double dy_pixels, int width, int height);
};

/// OpenGL-style right-handed look-at (eye space: x right, y up, looking down −z).
Eigen::Matrix4d look_at_matrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up);
/// OpenGL perspective projection; fov_y in radians.
Eigen::Matrix4d perspective_matrix(double fov_y, double aspect, double near_plane, double far_plane);

/// Empty when `camera` is within reach of `drawn` (the box of what is drawn): its distance
/// within [1e-6, 1e6] times the box's diagonal and its target within 1e6 diagonals of the box's
/// centre; else what is wrong ("distance 1e+300 is outside [1e-6, 1e6] times the mesh's size
/// (10.1)"). Such a camera (a damaged or hand-edited file) shows nothing of the mesh, or a
/// speck. Not a visibility test: a camera within reach may still look away.
std::string camera_reach_problem(const OrbitCamera& camera, const BoundingBox& drawn);

}  // namespace arapedit
