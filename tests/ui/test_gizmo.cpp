#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include <limits>

#include "geometry/errors.h"
#include "ui/gizmo.h"
#include "ui_test_views.h"

using namespace arapedit;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

ui::GizmoPose pose_at(const Eigen::Vector3d& origin) {
  ui::GizmoPose pose;
  pose.origin = origin;
  return pose;
}

Eigen::Vector2d px(const ui::ScreenView& view, const Eigen::Vector3d& p) {
  return view.project(p).pixel;
}

}  // namespace

TEST_CASE("gizmo: dragging along an axis gives the translation under the cursor") {
  const ui::ScreenView view = test::perspective_view({3, -4, 2.5});
  const ui::GizmoPose pose = pose_at({0.2, 0.1, 0.3});
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = Eigen::Vector3d::Unit(k);
    // Press on the axis handle, move the cursor to where the pivot + 0.7·axis projects.
    const Eigen::Vector3d grab = pose.origin + 0.3 * a;
    ui::GizmoDrag drag(k == 0 ? ui::GizmoPart::axis_x : k == 1 ? ui::GizmoPart::axis_y
                                                               : ui::GizmoPart::axis_z,
                       pose, view, px(view, grab));
    const ui::GizmoDelta d = drag.update(px(view, grab + 0.7 * a));
    CHECK((d.translation - 0.7 * a).norm() < 1e-6);
    CHECK(d.angle == 0.0);
    // Moving the cursor off the axis keeps the motion on the axis.
    const ui::GizmoDelta off = drag.update(px(view, grab + 0.4 * a) + Eigen::Vector2d(0, 30));
    CHECK(off.translation.cross(a).norm() < 1e-12);
    // Ctrl snapping rounds to the grid step.
    ui::SnapSettings snap;
    snap.enabled = true;
    snap.translate_step = 0.25;
    const ui::GizmoDelta snapped = drag.update(px(view, grab + 0.7 * a), snap);
    CHECK((snapped.translation - 0.75 * a).norm() < 1e-9);
  }
}

TEST_CASE("gizmo: plane and screen drags follow the cursor in their plane") {
  const ui::ScreenView view = test::perspective_view({2, -5, 3});
  const ui::GizmoPose pose = pose_at({0, 0, 0});
  const Eigen::Vector3d start(0.3, 0.35, 0.0), end(0.9, -0.2, 0.0);
  ui::GizmoDrag drag(ui::GizmoPart::plane_xy, pose, view, px(view, start));
  const ui::GizmoDelta d = drag.update(px(view, end));
  CHECK((d.translation - (end - start)).norm() < 1e-6);

  ui::GizmoDrag screen(ui::GizmoPart::screen, pose, view, px(view, pose.origin));
  const Eigen::Vector2d target = px(view, pose.origin) + Eigen::Vector2d(40, -25);
  const ui::GizmoDelta s = screen.update(target);
  CHECK((px(view, pose.origin + s.translation) - target).norm() < 1e-6);
  CHECK(std::abs(s.translation.dot(view.view_direction_at(pose.origin))) < 1e-9);
}

TEST_CASE("gizmo: dragging a rotation ring gives the angle swept on the ring") {
  const ui::ScreenView view = test::perspective_view({2, -3, 4});
  ui::GizmoPose pose = pose_at({0.1, 0.2, 0.0});
  const ui::GizmoLayout layout(pose, ui::GizmoMode::rotate, view);
  const double s = layout.world_size();
  // The z ring lies in the xy plane, starting at +x (ring basis u = x, v = y).
  auto ring_point = [&](double angle) {
    return Eigen::Vector3d(pose.origin + s * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0));
  };
  // −60° lies on the half facing the camera (the far half is not grabbable).
  CHECK(layout.hit_test(px(view, ring_point(-60 * kDeg))) == ui::GizmoPart::ring_z);
  CHECK(layout.hit_test(px(view, ring_point(120 * kDeg))) != ui::GizmoPart::ring_z);
  ui::GizmoDrag drag(ui::GizmoPart::ring_z, pose, view, px(view, ring_point(0.0)));
  ui::GizmoDelta d = drag.update(px(view, ring_point(30 * kDeg)));
  CHECK(d.angle == doctest::Approx(30 * kDeg).epsilon(1e-6));
  CHECK((d.rotation * Eigen::Vector3d::UnitX() -
         Eigen::Vector3d(std::cos(30 * kDeg), std::sin(30 * kDeg), 0)).norm() < 1e-6);
  // Successive updates accumulate past half a turn.
  for (int deg = 60; deg <= 270; deg += 30) d = drag.update(px(view, ring_point(deg * kDeg)));
  CHECK(d.angle == doctest::Approx(270 * kDeg).epsilon(1e-6));
  ui::SnapSettings snap;
  snap.enabled = true;
  d = drag.update(px(view, ring_point(277 * kDeg)), snap);
  CHECK(d.angle == doctest::Approx(270 * kDeg));

  // A rotated (local) frame rotates about its own axis.
  pose.axes = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d axis = pose.axes.col(2);
  const ui::GizmoLayout local(pose, ui::GizmoMode::rotate, view);
  const Eigen::Vector3d u = pose.axes.col(0), v = pose.axes.col(1);
  auto local_point = [&](double angle) {
    return Eigen::Vector3d(pose.origin + local.world_size() * (std::cos(angle) * u + std::sin(angle) * v));
  };
  ui::GizmoDrag local_drag(ui::GizmoPart::ring_z, pose, view, px(view, local_point(0.2)));
  const ui::GizmoDelta ld = local_drag.update(px(view, local_point(0.2 + 40 * kDeg)));
  CHECK(ld.angle == doctest::Approx(40 * kDeg).epsilon(1e-6));
  CHECK((ld.rotation * axis - axis).norm() < 1e-9);
}

TEST_CASE("gizmo: view ring, edge-on ring and trackball") {
  const ui::ScreenView view = test::perspective_view({0, -5, 0});
  const ui::GizmoPose pose = pose_at({0, 0, 0});
  const Eigen::Vector2d c = px(view, pose.origin);
  // A quarter turn counter-clockwise on screen rotates +90° about the axis toward the viewer.
  ui::GizmoDrag view_ring(ui::GizmoPart::ring_view, pose, view, c + Eigen::Vector2d(100, 0));
  view_ring.update(c + Eigen::Vector2d(70, -70));
  const ui::GizmoDelta q = view_ring.update(c + Eigen::Vector2d(0, -100));
  CHECK(q.angle == doctest::Approx(std::numbers::pi / 2));
  // Screen right (+x) turns toward screen up (+z here).
  CHECK((q.rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm() < 1e-9);

  // Off the screen's centre, the view ring still turns about the camera's axis (−y here).
  const ui::GizmoPose off_centre = pose_at({1.2, 0, 0.8});
  const Eigen::Vector2d oc = px(view, off_centre.origin);
  ui::GizmoDrag off_ring(ui::GizmoPart::ring_view, off_centre, view, oc + Eigen::Vector2d(100, 0));
  const Eigen::AngleAxisd off_turn(off_ring.update(oc + Eigen::Vector2d(0, -100)).rotation);
  CHECK(off_turn.angle() == doctest::Approx(std::numbers::pi / 2));
  CHECK((off_turn.axis() - Eigen::Vector3d(0, -1, 0)).norm() < 1e-12);

  // Looking along +y the x ring (in the yz plane) is seen edge-on: dragging along it turns.
  ui::GizmoDrag edge(ui::GizmoPart::ring_x, pose, view, c + Eigen::Vector2d(0, -90));
  const ui::GizmoDelta e = edge.update(c + Eigen::Vector2d(0, -90) + Eigen::Vector2d(0, 45));
  CHECK(std::abs(e.angle) == doctest::Approx(0.5));

  // Trackball: dragging right moves the front of the object to the right.
  ui::GizmoDrag ball(ui::GizmoPart::trackball, pose, view, c);
  const ui::GizmoDelta t = ball.update(c + Eigen::Vector2d(30, 0));
  const Eigen::Vector3d front = -view.forward();
  CHECK((t.rotation * front).dot(view.right()) > 0.2);
  CHECK(t.angle == doctest::Approx(30.0 / ui::GizmoStyle{}.radius));
}

TEST_CASE("gizmo layout: constant screen size and hover parts") {
  const ui::GizmoPose pose = pose_at({0, 0, 0});
  const ui::ScreenView near_view = test::perspective_view({0, -3, 0});
  const ui::ScreenView far_view = test::perspective_view({0, -30, 0});
  const ui::GizmoLayout a(pose, ui::GizmoMode::translate, near_view);
  const ui::GizmoLayout b(pose, ui::GizmoMode::translate, far_view);
  // The x axis is perpendicular to the view: its tip is `radius` pixels from the centre.
  CHECK((a.axes()[0].to - a.center()).norm() == doctest::Approx(90.0).epsilon(1e-3));
  CHECK((b.axes()[0].to - b.center()).norm() == doctest::Approx(90.0).epsilon(1e-3));
  CHECK(b.world_size() > 5 * a.world_size());
  // The y axis points into the screen: hidden, not grabbable.
  CHECK_FALSE(a.axes()[1].visible);

  CHECK(a.hit_test(a.center()) == ui::GizmoPart::screen);
  CHECK(a.hit_test(a.center() + Eigen::Vector2d(60, 2)) == ui::GizmoPart::axis_x);
  CHECK(a.hit_test(a.center() + Eigen::Vector2d(-3, -70)) == ui::GizmoPart::axis_z);
  CHECK(a.hit_test(a.center() + Eigen::Vector2d(33, -33)) == ui::GizmoPart::plane_zx);
  CHECK(a.hit_test(a.center() + Eigen::Vector2d(200, 200)) == ui::GizmoPart::none);

  const ui::GizmoLayout r(pose, ui::GizmoMode::rotate, near_view);
  CHECK(r.hit_test(r.center() + Eigen::Vector2d(63.64, -63.64)) == ui::GizmoPart::ring_y);  // face-on
  CHECK(r.hit_test(r.center() + Eigen::Vector2d(108, 0)) == ui::GizmoPart::ring_view);
  CHECK(r.hit_test(r.center() + Eigen::Vector2d(30, 30)) == ui::GizmoPart::trackball);
  CHECK(r.hit_test(r.center() + Eigen::Vector2d(150, 0)) == ui::GizmoPart::none);

  CHECK_THROWS_AS(ui::GizmoLayout(pose_at({0, -10, 0}), ui::GizmoMode::translate, near_view),
                  InvalidInputError);
  CHECK_THROWS_AS(ui::GizmoDrag(ui::GizmoPart::none, pose, near_view, {0, 0}), InvalidInputError);
  CHECK(ui::gizmo_part_axis(ui::GizmoPart::plane_zx) == 1);
  CHECK(ui::snap_to_step(0.37, 0.25) == doctest::Approx(0.25));
  // A step the user typed as 1e39 (infinite in the panel's float) leaves the value as it is:
  // round(v / inf) * inf had made every snapped drag NaN.
  CHECK(ui::snap_to_step(0.37, std::numeric_limits<double>::infinity()) == 0.37);
  CHECK(ui::snap_to_step(0.37, std::numeric_limits<double>::quiet_NaN()) == 0.37);
}
