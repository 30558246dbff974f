// Camera interaction math of src/ui/camera_controller: orbit direction and rate, pan following
// the cursor, zoom toward the cursor, framing, standard views, the ScreenView the picking uses
// and the session round trip. Each check is on a projected pixel or a direction, so a sign or
// factor slip in the math fails it.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "geometry/errors.h"
#include "render/camera.h"
#include "ui/camera_controller.h"

using namespace arapedit;

namespace {

constexpr int kWidth = 800, kHeight = 600;

OrbitCamera three_quarter_camera() {
  OrbitCamera c;
  c.target = {0.2, -0.1, 0.3};
  c.distance = 4.0;
  c.yaw_degrees = 35.0;
  c.pitch_degrees = 20.0;
  c.scene_radius = 1.0;
  return c;
}

Eigen::Vector2d pixel_of(const OrbitCamera& c, const Eigen::Vector3d& p) {
  return c.project_to_pixel(p, kWidth, kHeight).head<2>();
}

}  // namespace

TEST_CASE("orbit: dragging right turns the scene right, dragging down looks from higher up") {
  OrbitCamera c = three_quarter_camera();
  // A point between target and eye sits at the screen centre; the scene turning right moves it right.
  const Eigen::Vector3d near_point = c.target + 0.5 * c.distance * c.eye_direction();
  const Eigen::Vector2d centre = pixel_of(c, near_point);
  CHECK(centre.x() == doctest::Approx(kWidth / 2.0));

  ui::orbit_by_pixels(c, {40.0, 0.0});
  CHECK(c.yaw_degrees == doctest::Approx(35.0 - 40.0 * ui::kOrbitDegreesPerPixel));
  CHECK(c.pitch_degrees == doctest::Approx(20.0));
  CHECK(pixel_of(c, near_point).x() > centre.x() + 10.0);

  const double eye_height = c.eye().y();
  ui::orbit_by_pixels(c, {0.0, 30.0});
  CHECK(c.pitch_degrees == doctest::Approx(20.0 + 30.0 * ui::kOrbitDegreesPerPixel));
  CHECK(c.eye().y() > eye_height);  // looking from higher up
  CHECK(c.distance == doctest::Approx(4.0));
  CHECK((c.target - Eigen::Vector3d(0.2, -0.1, 0.3)).norm() < 1e-12);

  // Pitch never flips over the pole, however far the drag goes.
  ui::orbit_by_pixels(c, {0.0, 10000.0});
  CHECK(c.pitch_degrees == doctest::Approx(89.0));
  ui::orbit_by_pixels(c, {0.0, -20000.0});
  CHECK(c.pitch_degrees == doctest::Approx(-89.0));
}

TEST_CASE("pan: a point at the target's depth follows the mouse pixel for pixel") {
  OrbitCamera c = three_quarter_camera();
  const Eigen::Vector3d p = c.target + 0.3 * c.right() - 0.2 * c.up();  // at the target's depth
  const Eigen::Vector2d before = pixel_of(c, p);
  c.pan(37.0, -21.0, kWidth, kHeight);
  const Eigen::Vector2d after = pixel_of(c, p);
  CHECK(after.x() - before.x() == doctest::Approx(37.0).epsilon(1e-9));
  CHECK(after.y() - before.y() == doctest::Approx(-21.0).epsilon(1e-9));
  CHECK(c.distance == doctest::Approx(4.0));  // panning neither zooms
  CHECK(c.yaw_degrees == doctest::Approx(35.0));  // nor turns
}

TEST_CASE("zoom toward the cursor: the anchor stays at its pixel while the camera gets closer") {
  OrbitCamera c = three_quarter_camera();
  // An anchor off centre and off the target's depth (a surface point under the cursor).
  const Eigen::Vector3d anchor = c.target + 0.6 * c.right() + 0.35 * c.up() + 0.4 * c.eye_direction();
  const Eigen::Vector2d cursor = pixel_of(c, anchor);
  REQUIRE((cursor - Eigen::Vector2d(kWidth / 2.0, kHeight / 2.0)).norm() > 50.0);
  const Eigen::Vector3d view_dir = c.eye_direction();

  ui::zoom_toward(c, anchor, 2.0);
  CHECK(c.distance == doctest::Approx(4.0 * 0.85 * 0.85));
  CHECK((pixel_of(c, anchor) - cursor).norm() < 1e-6);
  CHECK((c.eye_direction() - view_dir).norm() < 1e-12);  // zoom does not turn the view
  CHECK((c.eye() - anchor).norm() < (three_quarter_camera().eye() - anchor).norm());

  ui::zoom_toward(c, anchor, -3.0);  // and back out
  CHECK(c.distance == doctest::Approx(4.0 * std::pow(0.85, -1.0)));
  CHECK((pixel_of(c, anchor) - cursor).norm() < 1e-6);

  SUBCASE("the dolly limit clamps the distance but still keeps the anchor at its pixel") {
    ui::zoom_toward(c, anchor, 200.0);
    CHECK(c.distance == doctest::Approx(1e-3 * c.scene_radius));
    CHECK((pixel_of(c, anchor) - cursor).norm() < 1e-4);
  }
  SUBCASE("no steps or a non-finite anchor change nothing") {
    const OrbitCamera before = c;
    ui::zoom_toward(c, anchor, 0.0);
    ui::zoom_toward(c, Eigen::Vector3d(NAN, 0, 0), 1.0);
    CHECK(c.distance == before.distance);
    CHECK(c.target == before.target);
  }
}

TEST_CASE("standard views look along the world axes and keep target and distance") {
  struct Case {
    ui::StandardView view;
    Eigen::Vector3d eye_direction;  // from target towards the eye, y-up
  };
  const double top = std::sin(89.0 * std::numbers::pi / 180.0);
  const Case cases[] = {
      {ui::StandardView::front, Eigen::Vector3d::UnitZ()},  {ui::StandardView::back, -Eigen::Vector3d::UnitZ()},
      {ui::StandardView::right, Eigen::Vector3d::UnitX()},  {ui::StandardView::left, -Eigen::Vector3d::UnitX()},
      {ui::StandardView::top, Eigen::Vector3d::UnitY()},    {ui::StandardView::bottom, -Eigen::Vector3d::UnitY()},
  };
  for (const Case& k : cases) {
    OrbitCamera c = three_quarter_camera();
    ui::set_standard_view(c, k.view);
    const Eigen::Vector3d d = c.eye_direction();
    // Top and bottom stop at the ±89° pitch limit: the dot product is sin(89°) there.
    const bool vertical = k.view == ui::StandardView::top || k.view == ui::StandardView::bottom;
    CHECK(d.dot(k.eye_direction) == doctest::Approx(vertical ? top : 1.0).epsilon(1e-9));
    CHECK(c.distance == doctest::Approx(4.0));
    CHECK((c.target - Eigen::Vector3d(0.2, -0.1, 0.3)).norm() < 1e-12);
  }
  // The right view shows +Z (the front) on the screen's left, as Blender's numpad 3.
  OrbitCamera c = three_quarter_camera();
  ui::set_standard_view(c, ui::StandardView::right);
  CHECK(pixel_of(c, c.target + Eigen::Vector3d(0, 0, 0.5)).x() < kWidth / 2.0 - 10.0);
}

TEST_CASE("frame_box: every corner visible, tight, orientation kept; a point gets a small box") {
  const BoundingBox box{Eigen::Vector3d(-0.36, -0.73, -0.11), Eigen::Vector3d(0.38, 0.52, 0.11)};
  OrbitCamera c = three_quarter_camera();
  c.distance = 50.0;
  ui::frame_box(c, box, static_cast<double>(kWidth) / kHeight);
  CHECK((c.target - box.center()).norm() < 1e-12);
  CHECK(c.yaw_degrees == doctest::Approx(35.0));
  CHECK(c.pitch_degrees == doctest::Approx(20.0));
  double reach = 0.0;  // the farthest corner from the centre, in NDC
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p((i & 1) ? box.max.x() : box.min.x(), (i & 2) ? box.max.y() : box.min.y(),
                            (i & 4) ? box.max.z() : box.min.z());
    const Eigen::Vector2d px = pixel_of(c, p);
    CHECK(px.x() >= 0.0);
    CHECK(px.x() <= kWidth);
    CHECK(px.y() >= 0.0);
    CHECK(px.y() <= kHeight);
    reach = std::max({reach, std::abs(2.0 * px.x() / kWidth - 1.0), std::abs(2.0 * px.y() / kHeight - 1.0)});
  }
  CHECK(reach == doctest::Approx(0.85).epsilon(0.02));  // tight: the default fill reached

  SUBCASE("framing a selection keeps the whole mesh's clip range") {
    c.scene_radius = 5.0;
    const BoundingBox small{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0.01, 0.01)};
    ui::frame_box(c, small, 1.0);
    CHECK(c.scene_radius == doctest::Approx(5.0));
    CHECK(c.distance < 1.0);
  }
  SUBCASE("a single vertex is framed at a finite, positive distance") {
    c.scene_radius = 2.0;
    const Eigen::Vector3d p(1.0, 2.0, 3.0);
    ui::frame_box(c, BoundingBox{p, p}, 1.0);
    CHECK((c.target - p).norm() < 1e-12);
    CHECK(std::isfinite(c.distance));
    CHECK(c.distance > 0.05 * 2.0);
    CHECK(c.distance < 2.0);
  }
}

TEST_CASE("bounding_box_of lists only the chosen rows, or all rows when none are chosen") {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 2, 3, -1, 5, 0, 4, -2, 1;
  const BoundingBox some = ui::bounding_box_of(V, {1, 2});
  CHECK(some.min == Eigen::Vector3d(-1, 2, 0));
  CHECK(some.max == Eigen::Vector3d(1, 5, 3));
  const BoundingBox all = ui::bounding_box_of(V, {});
  CHECK(all.min == Eigen::Vector3d(-1, -2, 0));
  CHECK(all.max == Eigen::Vector3d(4, 5, 3));
}

TEST_CASE("screen_view_of projects and casts rays exactly as the camera does") {
  const OrbitCamera c = three_quarter_camera();
  const ui::ScreenView view = ui::screen_view_of(c, kWidth, kHeight);
  const Eigen::Vector3d p = c.target + Eigen::Vector3d(0.3, 0.2, -0.1);
  const ui::ProjectedPoint projected = view.project(p);
  CHECK(projected.in_front);
  CHECK((projected.pixel - pixel_of(c, p)).norm() < 1e-9);
  // The ray through that pixel passes through the point.
  const ui::Ray ray = view.ray_through_pixel(projected.pixel);
  const Eigen::Vector3d d = p - ray.origin;
  CHECK((d - d.dot(ray.direction) * ray.direction).norm() < 1e-9);
  CHECK((view.eye() - c.eye()).norm() < 1e-9);
  CHECK_THROWS_AS(ui::screen_view_of(c, 0, kHeight), InvalidInputError);
}

TEST_CASE("a camera survives the session round trip; a saved pitch beyond the pole is clamped") {
  OrbitCamera c = three_quarter_camera();
  c.fov_y_degrees = 40.0;
  const SessionCamera saved = ui::to_session_camera(c);
  OrbitCamera restored;
  ui::apply_session_camera(saved, restored);
  CHECK((restored.eye() - c.eye()).norm() < 1e-12);
  CHECK(restored.fov_y_degrees == doctest::Approx(40.0));

  SessionCamera odd = saved;
  odd.pitch_degrees = 120.0;
  odd.distance = -1.0;  // invalid: the current distance stays
  ui::apply_session_camera(odd, restored);
  CHECK(restored.pitch_degrees == doctest::Approx(89.0));
  CHECK(restored.distance == doctest::Approx(4.0));
}

TEST_CASE("a Z-up camera survives the session round trip; the up axis changes the view") {
  OrbitCamera c = three_quarter_camera();
  c.up_axis = UpAxis::z;
  const SessionCamera saved = ui::to_session_camera(c);
  CHECK(saved.z_up);
  OrbitCamera restored;
  CHECK(restored.up_axis == UpAxis::y);
  ui::apply_session_camera(saved, restored);
  CHECK(restored.up_axis == UpAxis::z);
  CHECK((restored.eye() - c.eye()).norm() < 1e-12);
  CHECK(restored.world_up() == Eigen::Vector3d::UnitZ());

  OrbitCamera y_up = c;
  y_up.up_axis = UpAxis::y;
  CHECK_FALSE(ui::to_session_camera(y_up).z_up);
  CHECK((y_up.eye() - c.eye()).norm() > 1e-3);  // the same angles look from elsewhere
  ui::apply_session_camera(ui::to_session_camera(y_up), restored);
  CHECK(restored.up_axis == UpAxis::y);
}
