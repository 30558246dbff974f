#pragma once
// ModalTransform: Blender-style keyboard transforms. G (grab) or R (rotate) starts one; the
// mouse then drives it without any button held; X/Y/Z constrain it to an axis (first press:
// world axis, second: the group's local axis, third: free again); Ctrl snaps; Enter or a
// left click confirms, Esc or a right click cancels (the caller restores the start state).
// Typing a number (digits, '.', '-' flips the sign, Backspace) sets the amount exactly, as in
// Blender: a distance along the axis (X when unconstrained) or an angle in degrees.
// Thread-safety: a value type without shared state.
#include <string>

#include <Eigen/Core>

#include "ui/gizmo.h"
#include "ui/screen_view.h"

namespace arapedit::ui {

enum class ModalKind { grab, rotate };

class ModalTransform {
 public:
  /// `pose.axes` is the group's local frame (used for the second press of X/Y/Z).
  ModalTransform(ModalKind kind, const GizmoPose& pose, const ScreenView& view,
                 const Eigen::Vector2d& mouse_start);

  /// X (0), Y (1) or Z (2) pressed: cycles world axis → local axis → unconstrained.
  /// \throw InvalidInputError for an axis outside 0..2.
  void toggle_axis(int axis);

  /// A typed character: '0'..'9' or '.' extend the number, '-' flips its sign; others are
  /// ignored. Once a number is typed it, not the mouse, sets the amount.
  void type_character(char c);
  /// Backspace: drops the last typed character (the sign last); with nothing left the mouse
  /// drives again.
  void erase_character();
  /// What has been typed, e.g. "-1.5" ("" when nothing).
  [[nodiscard]] std::string typed() const;
  /// The transform from the start to `mouse` (or the typed amount).
  [[nodiscard]] GizmoDelta update(const Eigen::Vector2d& mouse, const SnapSettings& snap) const;

  [[nodiscard]] ModalKind kind() const { return kind_; }
  [[nodiscard]] int axis() const { return axis_; }  ///< −1 when unconstrained
  [[nodiscard]] bool local() const { return local_; }
  /// The constraint axis direction (world), or zero when unconstrained.
  [[nodiscard]] Eigen::Vector3d axis_direction() const;
  [[nodiscard]] const GizmoPose& pose() const { return pose_; }
  /// A one-line description for the HUD, e.g. "Grab along X (local): 0.250".
  [[nodiscard]] std::string describe(const GizmoDelta& delta) const;

 private:
  ModalKind kind_;
  GizmoPose pose_;
  ScreenView view_;
  Eigen::Vector2d start_;
  Eigen::Vector2d center_px_;
  int axis_ = -1;
  bool local_ = false;
  std::string digits_;    // typed digits and '.', without the sign
  bool negative_ = false;  // '-' typed an odd number of times
  [[nodiscard]] bool has_typed_value() const;
  [[nodiscard]] double typed_value() const;
};

}  // namespace arapedit::ui
