#pragma once
// Cameras shared by the UI tests.
#include <numbers>

#include "render/camera.h"
#include "ui/screen_view.h"

namespace arapedit::test {

/// A perspective camera at `eye` looking at `target` (z up unless told), 800×600 pixels, 45°.
inline ui::ScreenView perspective_view(const Eigen::Vector3d& eye,
                                       const Eigen::Vector3d& target = Eigen::Vector3d::Zero(),
                                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  return ui::ScreenView(look_at_matrix(eye, target, up),
                        perspective_matrix(std::numbers::pi / 4.0, 800.0 / 600.0, 0.01, 100.0),
                        800.0, 600.0);
}

/// An orthographic camera looking down −z onto the square [−1,1]² from z = 5, 400×400 pixels.
inline ui::ScreenView top_ortho_view() {
  return ui::ScreenView(look_at_matrix({0, 0, 5}, {0, 0, 0}, {0, 1, 0}),
                        ui::orthographic(-1, 1, -1, 1, 0.1, 10.0), 400.0, 400.0);
}

}  // namespace arapedit::test
