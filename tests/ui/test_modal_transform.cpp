#include <numbers>

#include <doctest/doctest.h>

#include "geometry/errors.h"
#include "ui/modal_transform.h"
#include "ui_test_views.h"

using namespace arapedit;

TEST_CASE("modal grab: free in the view plane, or along a world or local axis") {
  const ui::ScreenView view = test::perspective_view({3, -4, 2});
  ui::GizmoPose pose;
  pose.origin = {0.1, 0.2, 0.3};
  pose.axes = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector2d start = view.project(pose.origin).pixel + Eigen::Vector2d(15, 5);
  ui::ModalTransform grab(ui::ModalKind::grab, pose, view, start);
  const Eigen::Vector2d move(35, -20);
  ui::GizmoDelta d = grab.update(start + move, {});
  // Free: the pivot follows the cursor exactly.
  CHECK((view.project(pose.origin + d.translation).pixel - (view.project(pose.origin).pixel + move))
            .norm() < 1e-6);

  grab.toggle_axis(0);
  CHECK(grab.axis() == 0);
  CHECK_FALSE(grab.local());
  d = grab.update(start + move, {});
  CHECK(d.translation.y() == 0.0);
  CHECK(d.translation.z() == 0.0);
  CHECK(d.translation.x() > 0.0);  // the x axis points right on screen from this camera

  grab.toggle_axis(0);  // second press: local x
  CHECK(grab.local());
  d = grab.update(start + move, {});
  const Eigen::Vector3d local_x = pose.axes.col(0);
  CHECK(d.translation.cross(local_x).norm() < 1e-12);
  CHECK(d.translation.norm() > 0.0);

  grab.toggle_axis(0);  // third press: free again
  CHECK(grab.axis() == -1);
  grab.toggle_axis(2);
  CHECK(grab.axis() == 2);
  CHECK_FALSE(grab.local());
  ui::SnapSettings snap;
  snap.enabled = true;
  snap.translate_step = 0.5;
  d = grab.update(start + Eigen::Vector2d(0, -300), snap);
  CHECK(d.translation.z() > 0.0);
  CHECK(std::fmod(d.translation.z(), 0.5) == doctest::Approx(0.0));
  CHECK_THROWS_AS(grab.toggle_axis(3), InvalidInputError);
  CHECK(grab.describe(d).find("Grab along Z (world)") == 0);
  // Rounding's leftovers in the other components read as 0, not 4.441e-16.
  ui::GizmoDelta rounded;
  rounded.translation = {0.7307, 4.440892098500626e-16, -0.5116};
  CHECK(grab.describe(rounded).find(": 0.7307 0 -0.5116") != std::string::npos);
}

TEST_CASE("modal rotate: the angle the cursor sweeps around the pivot") {
  const ui::ScreenView view = test::perspective_view({0, -5, 0});
  ui::GizmoPose pose;
  const Eigen::Vector2d c = view.project(pose.origin).pixel;
  ui::ModalTransform rotate(ui::ModalKind::rotate, pose, view, c + Eigen::Vector2d(50, 0));
  // A quarter turn counter-clockwise on screen: +90° about the axis toward the viewer (−y).
  ui::GizmoDelta d = rotate.update(c + Eigen::Vector2d(0, -80), {});
  CHECK(d.angle == doctest::Approx(std::numbers::pi / 2));
  CHECK((d.rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
  // Constrained to world y, which points away from this viewer: the sign flips so the mesh
  // still turns the way the cursor does on screen.
  rotate.toggle_axis(1);
  d = rotate.update(c + Eigen::Vector2d(0, -80), {});
  CHECK(d.angle == doctest::Approx(-std::numbers::pi / 2));
  CHECK((d.rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
  ui::SnapSettings snap;
  snap.enabled = true;
  rotate.toggle_axis(1);
  rotate.toggle_axis(1);  // back to free
  d = rotate.update(c + Eigen::Vector2d(50, -20), snap);  // ≈ 21.8°
  CHECK(d.angle == doctest::Approx(15.0 * std::numbers::pi / 180.0));
}

TEST_CASE("modal rotate about the view axis turns about the camera's axis, wherever the pivot is on screen") {
  // Looking straight along +y at the origin, with the pivot well off the screen's centre: a
  // typed 90° is a pure turn about −y (out of the screen), not about the ray to the pivot.
  const ui::ScreenView view = test::perspective_view({0, -5, 0});
  ui::GizmoPose pose;
  pose.origin = {1.2, 0.0, 0.8};
  const Eigen::Vector2d start = view.project(pose.origin).pixel;
  ui::ModalTransform rotate(ui::ModalKind::rotate, pose, view, start + Eigen::Vector2d(30, 0));
  for (char c : std::string("90")) rotate.type_character(c);
  const ui::GizmoDelta d = rotate.update(start + Eigen::Vector2d(10, 20), {});
  const Eigen::AngleAxisd turn(d.rotation);
  CHECK(turn.angle() == doctest::Approx(std::numbers::pi / 2));
  CHECK((turn.axis() - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);
}

TEST_CASE("modal transforms take a typed amount: a distance along the axis, an angle in degrees") {
  const ui::ScreenView view = test::perspective_view({3, -4, 2});
  ui::GizmoPose pose;
  pose.origin = {0.1, 0.2, 0.3};
  pose.axes = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector2d start = view.project(pose.origin).pixel;
  const Eigen::Vector2d elsewhere = start + Eigen::Vector2d(40, -25);

  ui::ModalTransform grab(ui::ModalKind::grab, pose, view, start);
  grab.toggle_axis(1);
  for (char c : std::string("1.5")) grab.type_character(c);
  grab.type_character('.');  // a second point is ignored
  grab.type_character('x');  // so is anything else
  CHECK(grab.typed() == "1.5");
  ui::GizmoDelta d = grab.update(elsewhere, {});  // the mouse no longer matters
  CHECK(d.translation == Eigen::Vector3d(0, 1.5, 0));
  grab.type_character('-');
  CHECK(grab.typed() == "-1.5");
  CHECK(grab.update(elsewhere, {}).translation == Eigen::Vector3d(0, -1.5, 0));
  CHECK(grab.describe(d).find("-1.5") != std::string::npos);
  grab.toggle_axis(1);  // local y
  CHECK((grab.update(elsewhere, {}).translation - (-1.5) * pose.axes.col(1)).norm() < 1e-15);
  for (int i = 0; i < 4; ++i) grab.erase_character();  // "5", ".", "1", then the sign
  CHECK(grab.typed().empty());
  CHECK(grab.update(start, {}).translation.norm() < 1e-12);  // the mouse drives again

  // '-' alone flips the mouse's amount.
  ui::ModalTransform flipped(ui::ModalKind::grab, pose, view, start);
  const Eigen::Vector3d by_mouse = flipped.update(elsewhere, {}).translation;
  flipped.type_character('-');
  CHECK((flipped.update(elsewhere, {}).translation + by_mouse).norm() < 1e-15);

  ui::ModalTransform free_grab(ui::ModalKind::grab, pose, view, start);
  free_grab.type_character('2');
  CHECK(free_grab.update(elsewhere, {}).translation == Eigen::Vector3d(2, 0, 0));  // Blender: along X
  CHECK(free_grab.describe(free_grab.update(elsewhere, {})).starts_with("Grab along X (world): 2 (typed"));
  ui::ModalTransform free_rotate(ui::ModalKind::rotate, pose, view, start + Eigen::Vector2d(30, 0));
  free_rotate.type_character('3');
  CHECK(free_rotate.describe(free_rotate.update(elsewhere, {})).starts_with("Rotate about the view axis: 3 deg"));

  ui::ModalTransform rotate(ui::ModalKind::rotate, pose, view, start + Eigen::Vector2d(30, 0));
  rotate.toggle_axis(2);
  for (char c : std::string("-90")) rotate.type_character(c);
  d = rotate.update(elsewhere, {});
  CHECK(d.angle == doctest::Approx(-std::numbers::pi / 2));
  const Eigen::Vector3d turned = d.rotation * Eigen::Vector3d::UnitX();
  CHECK((turned - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);  // right-hand rule about +Z
}
