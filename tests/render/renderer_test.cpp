// Renderer data flow: what an update uploads (and what it must not), and input validation.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "geometry/errors.h"
#include "geometry/mesh_simplification.h"
#include "geometry/procedural_shapes.h"
#include "geometry/vertex_normals.h"
#include "render/headless_renderer.h"
#include "golden_image.h"
#include "render_scenes.h"
#include "test_support.h"

using namespace arapedit;

TEST_CASE("updating positions re-uploads positions and normals only, without reallocating") {
  HeadlessRenderer headless(4);
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  const auto nv = static_cast<long long>(cactus.num_vertices());
  r.set_mesh(cactus);
  const OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), test::kShotAspect);
  (void)headless.render(camera, 64, 40, RenderStyle{});
  const MeshBuffers::Stats before = r.buffer_stats();
  CHECK(before.allocations == 3);  // positions, normals, triangle indices

  Eigen::MatrixX3d V = cactus.V;
  for (int frame = 0; frame < 50; ++frame) {
    V.col(1).array() += 0.01;
    r.update_positions(V);
    (void)headless.render(camera, 64, 40, RenderStyle{});
  }
  const MeshBuffers::Stats after = r.buffer_stats();
  CHECK(after.allocations == before.allocations);
  CHECK(after.sub_uploads - before.sub_uploads == 2 * 50);
  CHECK(after.bytes_uploaded - before.bytes_uploaded == 50 * 2 * nv * 3 * 4);
  CHECK(r.shader_builds() == 1);
  CHECK(r.bounds().min.y() == doctest::Approx(cactus.V.col(1).minCoeff() + 0.5).epsilon(1e-5));
  CHECK(r.rest_bounds().min.y() == doctest::Approx(cactus.V.col(1).minCoeff()));
}

TEST_CASE("handles and scalar fields allocate once, then update in place; a new vertex count reallocates") {
  HeadlessRenderer headless(0);
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  r.set_mesh(cactus);
  const OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), 1.0);
  RenderStyle style;
  std::vector<HandleMarker> markers = {{0, MarkerRole::anchor, {}}, {10, MarkerRole::movable, {}}};
  r.set_handles(markers);
  (void)headless.render(camera, 32, 32, style);
  const long long with_handles = r.buffer_stats().allocations;
  CHECK(with_handles == 3 + 3);  // + handle colours, radii, handle indices

  markers[1].role = MarkerRole::hovered;  // hovering changes a colour: an in-place upload
  r.set_handles(markers);
  (void)headless.render(camera, 32, 32, style);
  CHECK(r.buffer_stats().allocations == with_handles);
  (void)headless.render(camera, 32, 32, style);  // nothing changed: nothing uploaded
  const long long uploads = r.buffer_stats().sub_uploads;
  (void)headless.render(camera, 32, 32, style);
  CHECK(r.buffer_stats().sub_uploads == uploads);
  r.set_handles(markers);  // the same list again (the editor re-sends it on every frame of a drag)
  (void)headless.render(camera, 32, 32, style);
  CHECK(r.buffer_stats().sub_uploads == uploads);

  Eigen::VectorXd values = cactus.V.col(1);
  r.set_scalar_field(values, values.minCoeff(), values.maxCoeff());
  r.set_scalar_field(values * 2.0, values.minCoeff(), values.maxCoeff());
  CHECK(r.buffer_stats().allocations == with_handles + 1);

  const Mesh bigger = subdivide_midpoint(cactus);
  r.set_mesh(bigger);
  CHECK(r.buffer_stats().allocations == with_handles + 1 + 3);
  CHECK(r.num_vertices() == bigger.num_vertices());
}

namespace {
std::vector<HandleMarker> anchors_where(const Mesh& mesh, const std::function<bool(const Eigen::Vector3d&)>& inside) {
  std::vector<HandleMarker> markers;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (inside(mesh.V.row(v).transpose())) markers.push_back({v, MarkerRole::anchor, {}});
  return markers;
}

// The cactus framed, plain style, a disc budget of 100 vertices a role.
struct HandleScene {
  HeadlessRenderer headless;
  Renderer& r;
  const Mesh cactus = make_cactus();
  OrbitCamera camera;
  RenderStyle style = test::plain_style();
  explicit HandleScene(int samples) : headless(samples), r(headless.renderer()) {
    r.set_mesh(cactus);
    camera = OrbitCamera::framing(r.rest_bounds(), 1.0);
    style.handles.max_discs_per_role = 100;
  }
};
}  // namespace

TEST_CASE("handle regions tint the surface; a role with more vertices than max_discs_per_role draws no discs on them") {
  HandleScene scene(0);
  auto& [headless, r, cactus, camera, style] = scene;
  const Image plain = headless.render(camera, 64, 64, style);

  const double low = cactus.V.col(1).minCoeff(), high = cactus.V.col(1).maxCoeff();
  const double middle = 0.5 * (low + high);
  // The upper 30% anchored: set B, drawn first on a fresh renderer.
  const std::vector<HandleMarker> upper = anchors_where(cactus, [&](const Eigen::Vector3d& p) {
    return p.y() > low + 0.7 * (high - low);
  });
  REQUIRE(upper.size() > 100);
  r.set_handles(upper);
  const Image upper_fresh = headless.render(camera, 64, 64, style);
  CHECK(r.disc_count() == 0);

  // The lower half anchored (far more than 100 vertices), and one vertex hovered.
  std::vector<HandleMarker> markers = anchors_where(cactus, [&](const Eigen::Vector3d& p) { return p.y() < middle; });
  const int anchors = static_cast<int>(markers.size());
  REQUIRE(anchors > 100);
  int upper_vertex = 0;
  while (cactus.V(upper_vertex, 1) < middle) ++upper_vertex;
  markers.push_back({markers.front().vertex, MarkerRole::hovered, {}});  // its last role wins
  markers.push_back({upper_vertex, MarkerRole::hovered, {}});
  r.set_handles(markers);
  const Image tinted = headless.render(camera, 64, 64, style);
  const int region = r.region_triangle_count();
  CHECK(region > 0);
  CHECK(r.disc_count() == 2);  // only the hovered ones are discs (the re-listed vertex is hovered)
  // The anchored half turns red: its green falls far more than its red where it was grey.
  int redder = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const std::uint8_t* a = plain.pixel(x, y);
      const std::uint8_t* b = tinted.pixel(x, y);
      if (a[1] - b[1] > 20 && 2 * (a[0] - b[0]) < a[1] - b[1]) ++redder;
    }
  MESSAGE(redder << " of 4096 pixels tinted red");
  CHECK(redder > 100);  // 293 here; none without the tint
  for (int y = 0; y < 16; ++y)  // the top of the cactus, far from the anchored half, is untouched
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 4; ++c) CHECK(plain.pixel(x, y)[c] == tinted.pixel(x, y)[c]);

  // Another dense set after it: the first leaves nothing behind, and none after a new mesh of
  // the same vertex count either (there the old set covers every vertex, the new one only the
  // upper half of the indices, so its upload's span misses the rest).
  r.set_handles(upper);
  CHECK(headless.render(camera, 64, 64, style).rgba == upper_fresh.rgba);
  std::vector<HandleMarker> every, later_half;
  for (int v = 0; v < cactus.num_vertices(); ++v) {
    every.push_back({v, MarkerRole::anchor, {}});
    if (2 * v >= cactus.num_vertices()) later_half.push_back({v, MarkerRole::anchor, {}});
  }
  r.set_mesh(cactus);
  r.set_handles(later_half);
  const Image later_half_fresh = headless.render(camera, 64, 64, style);
  r.set_handles(every);
  (void)headless.render(camera, 64, 64, style);
  r.set_mesh(cactus);
  r.set_handles(later_half);
  CHECK(headless.render(camera, 64, 64, style).rgba == later_half_fresh.rgba);
  CHECK(later_half_fresh.rgba != plain.rgba);
  r.set_handles(markers);
  (void)headless.render(camera, 64, 64, style);

  // Under the budget again: discs over the same tint, so crossing the limit only takes them away.
  style.handles.max_discs_per_role = 100000;
  (void)headless.render(camera, 64, 64, style);
  CHECK(r.region_triangle_count() == region);
  CHECK(r.disc_count() == anchors + 1);
  style.handles.max_discs_per_role = 100;
  r.set_handles({});
  CHECK(headless.render(camera, 64, 64, style).rgba == plain.rgba);
  CHECK(r.disc_count() == 0);

  // The wireframe and flat shading are tinted the same way.
  style.wireframe = true;
  const Image wire_plain = headless.render(camera, 64, 64, style);
  r.set_handles(upper);
  CHECK(headless.render(camera, 64, 64, style).rgba != wire_plain.rgba);
  CHECK(r.disc_count() == 0);
}

TEST_CASE("a dense role's lone vertices stay discs; the simplified surface has its own regions; a white tint is no tint") {
  HandleScene scene(4);
  auto& [headless, r, cactus, camera, style] = scene;
  const double middle = 0.5 * (cactus.V.col(1).minCoeff() + cactus.V.col(1).maxCoeff());
  std::vector<HandleMarker> markers = anchors_where(cactus, [&](const Eigen::Vector3d& p) { return p.y() < middle; });
  int pin = 0;  // a vertex of the top, none of whose neighbours is an anchor
  for (int v = 0; v < cactus.num_vertices(); ++v)
    if (cactus.V(v, 1) > cactus.V(pin, 1)) pin = v;
  markers.push_back({pin, MarkerRole::anchor, {}});
  r.set_handles(markers);
  (void)headless.render(camera, 64, 64, style);
  CHECK(r.disc_count() == 1);
  CHECK(r.region_triangle_count() > 0);
  CHECK(r.region_triangle_count(true) == r.region_triangle_count());  // no simplified list yet

  // The simplified surface (drawn while dragging) lists its own triangles of the region: the
  // full mesh's would fight its coarser depth.
  r.set_simplified_faces(simplify_by_vertex_removal(cactus.V, cactus.F, {.target_faces = 1200}).F);
  style.simplified_surface = true;
  style.show_handles = false;
  const Image coarse_plain = headless.render(camera, 64, 64, style);
  style.show_handles = true;
  const Image coarse_tinted = headless.render(camera, 64, 64, style);
  CHECK(r.region_triangle_count(true) > 0);
  CHECK(r.region_triangle_count(true) < r.region_triangle_count() / 2);
  CHECK(coarse_tinted.rgba != coarse_plain.rgba);

  // White at full strength multiplies by one: the picture stays the plain one (the pass's blend
  // touches neither the colour elsewhere nor the alpha), discs aside.
  style.simplified_surface = false;
  style.show_handles = false;
  const Image plain = headless.render(camera, 64, 64, style);
  style.show_handles = true;
  style.handles.anchor = {1.0f, 1.0f, 1.0f};
  style.handles.tint_strength = 1.0f;
  markers.pop_back();
  r.set_handles(markers);
  const Image white = headless.render(camera, 64, 64, style);
  CHECK(r.disc_count() == 0);
  int worst = 0;
  for (std::size_t i = 0; i < white.rgba.size(); ++i) worst = std::max(worst, std::abs(white.rgba[i] - plain.rgba[i]));
  CHECK(worst <= 1);
}

TEST_CASE("bad input is refused with InvalidInputError, leaving the renderer usable") {
  HeadlessRenderer headless(0);
  Renderer& r = headless.renderer();
  const Mesh box = test::make_box(2, 2, 2, 1, 1, 1);
  r.set_mesh(box);

  Eigen::MatrixX3d fewer = box.V.topRows(box.V.rows() - 1);
  CHECK_THROWS_WITH_AS(r.update_positions(fewer), doctest::Contains("positions for a mesh of"), InvalidInputError);
  Eigen::MatrixX3d nan = box.V;
  nan(3, 1) = std::nan("");
  CHECK_THROWS_WITH_AS(r.update_positions(nan), doctest::Contains("not finite"), InvalidInputError);
  CHECK_THROWS_AS(r.set_mesh(nan, box.F), InvalidInputError);
  Eigen::MatrixX3i bad_faces = box.F;
  bad_faces(0, 2) = box.num_vertices();
  CHECK_THROWS_WITH_AS(r.set_mesh(box.V, bad_faces), doctest::Contains("outside"), InvalidInputError);
  const std::vector<HandleMarker> bad_handle = {{box.num_vertices(), MarkerRole::anchor, {}}};
  CHECK_THROWS_AS(r.set_handles(bad_handle), InvalidInputError);
  CHECK_THROWS_AS(r.set_scalar_field(Eigen::VectorXd::Zero(3), 0, 1), InvalidInputError);
  CHECK_THROWS_AS((void)headless.render(OrbitCamera{}, 0, 10, RenderStyle{}), InvalidInputError);

  r.set_mesh(box);  // still works
  const Image image = headless.render(OrbitCamera::framing(r.rest_bounds(), 1.0), 16, 16, RenderStyle{});
  CHECK(image.width == 16);
}

TEST_CASE("an empty mesh draws just the background") {
  HeadlessRenderer headless(0);
  headless.renderer().set_mesh(Eigen::MatrixX3d(0, 3), Eigen::MatrixX3i(0, 3));
  const Image image = headless.render(OrbitCamera{}, 8, 8, test::plain_style());
  for (std::size_t i = 0; i < image.rgba.size(); ++i) CHECK(image.rgba[i] == 255);
}

TEST_CASE("update_packed (a live frame's floats and normals) draws the same image as update_positions") {
  HeadlessRenderer headless(0);
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  r.set_mesh(cactus);
  const OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), 1.0);
  Eigen::MatrixX3d V = cactus.V;
  V.col(0).array() += 0.3 * V.col(1).array();  // a shear: the normals change
  r.update_positions(V);
  const Image expected = headless.render(camera, 48, 48, RenderStyle{});

  std::vector<float> positions(static_cast<std::size_t>(3 * V.rows())), normals(positions.size());
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) positions[static_cast<std::size_t>(3 * i + k)] = static_cast<float>(V(i, k));
  compute_vertex_normals(std::span<const float>(positions), cactus.F, normals);
  r.update_positions(cactus.V);  // something else first, so the packed upload must change it back
  r.update_packed(positions, normals);
  const Image packed = headless.render(camera, 48, 48, RenderStyle{});
  CHECK(packed.rgba == expected.rgba);
  CHECK(r.bounds().max.x() == doctest::Approx(V.col(0).maxCoeff()).epsilon(1e-5));

  CHECK_THROWS_AS(r.update_packed(std::span<const float>(positions).first(3), normals), InvalidInputError);
  positions[4] = NAN;
  CHECK_THROWS_WITH_AS(r.update_packed(positions, normals), doctest::Contains("not finite"), InvalidInputError);
}

TEST_CASE("the backdrop cache: the same image as drawing it, redrawn only when an input changes") {
  HeadlessRenderer headless(0);  // single-sampled: the cached path
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  r.set_mesh(cactus);
  OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), 1.5);
  camera.pitch_degrees = 25.0;  // from above: the grid and its shadow show
  RenderStyle cached, direct;
  direct.cache_backdrop = false;

  const Image uncached = headless.render(camera, 96, 64, direct);
  CHECK(r.backdrop_redraws() == 0);
  const Image first = headless.render(camera, 96, 64, cached);
  CHECK(r.backdrop_redraws() == 1);
  CHECK(first.rgba == uncached.rgba);
  for (int frame = 0; frame < 3; ++frame) (void)headless.render(camera, 96, 64, cached);
  CHECK(r.backdrop_redraws() == 1);  // nothing changed: blitted, not redrawn

  // A new pose never redraws it (the contact shadow, which follows the pose, is drawn over it
  // every frame), and the image still matches the uncached one.
  Eigen::MatrixX3d V = cactus.V;
  V.col(0).array() += 0.1 * r.rest_bounds().diagonal();
  r.update_positions(V);
  const Image moved = headless.render(camera, 96, 64, cached);
  CHECK(r.backdrop_redraws() == 1);
  CHECK(moved.rgba == headless.render(camera, 96, 64, direct).rgba);
  CHECK(moved.rgba != first.rgba);

  camera.orbit(10.0, 0.0);
  (void)headless.render(camera, 96, 64, cached);
  CHECK(r.backdrop_redraws() == 2);
  (void)headless.render(camera, 80, 64, cached);  // a new size
  CHECK(r.backdrop_redraws() == 3);
  RenderStyle no_grid = cached;
  no_grid.ground_grid = false;
  (void)headless.render(camera, 80, 64, no_grid);
  CHECK(r.backdrop_redraws() == 4);

  // Multisampled targets cannot take a blit: drawn directly, the cache is not touched.
  HeadlessRenderer msaa(4);
  msaa.renderer().set_mesh(cactus);
  (void)msaa.render(camera, 96, 64, cached);
  CHECK((msaa.samples() == 0 || msaa.renderer().backdrop_redraws() == 0));
}

TEST_CASE("back faces are culled only on closed, outward meshes, without changing what is seen") {
  HeadlessRenderer headless(0);
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  r.set_mesh(cactus);
  CHECK(r.culls_back_faces());
  const OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), 1.5);
  RenderStyle culled, all_faces;
  all_faces.cull_hidden_back_faces = false;
  const Image a = headless.render(camera, 96, 64, culled);
  const Image b = headless.render(camera, 96, 64, all_faces);
  CHECK(a.rgba == b.rgba);

  // Turned inside out, the same closed mesh must not be culled (its outside is back faces).
  Mesh inside_out = cactus;
  inside_out.F.col(0).swap(inside_out.F.col(1));
  r.set_mesh(inside_out);
  CHECK_FALSE(r.culls_back_faces());
  r.set_mesh(make_plane_grid(6, 6, 1.0, 1.0));
  CHECK_FALSE(r.culls_back_faces());
}

TEST_CASE("the simplified surface: drawn only when asked, follows the same pose, looks nearly the same") {
  HeadlessRenderer headless(0);
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  r.set_mesh(cactus);
  const OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), 1.5);
  RenderStyle full, simplified;
  simplified.simplified_surface = true;
  const Image reference = headless.render(camera, 192, 128, full);
  CHECK(headless.render(camera, 192, 128, simplified).rgba == reference.rgba);  // none set yet: the full list

  const auto coarse = simplify_by_vertex_removal(cactus.V, cactus.F, {.target_faces = 1200});
  r.set_simplified_faces(coarse.F);
  CHECK(r.num_simplified_faces() == coarse.F.rows());
  CHECK(r.culls_back_faces());
  CHECK(headless.render(camera, 192, 128, full).rgba == reference.rgba);
  const Image rough = headless.render(camera, 192, 128, simplified);
  CHECK(rough.rgba != reference.rgba);
  const auto near = test::compare_images(rough, reference, 40);
  MESSAGE("simplified cactus (", coarse.F.rows(), " of ", cactus.F.rows(), " triangles): ",
          100.0 * near.differing_fraction, "% of pixels differ by more than 40");
  CHECK(near.differing_fraction < 0.02);

  // A pose moves both lists: they share the vertex buffers, nothing else is uploaded.
  const long long allocations = r.buffer_stats().allocations;
  Eigen::MatrixX3d V = cactus.V;
  V.col(0).array() += 0.3 * (V.col(1).array() - V.col(1).minCoeff());
  r.update_positions(V);
  const Image posed_full = headless.render(camera, 192, 128, full);
  const Image posed_rough = headless.render(camera, 192, 128, simplified);
  CHECK(r.buffer_stats().allocations == allocations);
  CHECK(test::compare_images(posed_rough, rough, 40).differing_fraction > 0.05);
  CHECK(test::compare_images(posed_rough, posed_full, 40).differing_fraction < 0.02);

  CHECK_THROWS_AS(r.set_simplified_faces(Eigen::MatrixX3i::Constant(1, 3, cactus.num_vertices())), InvalidInputError);
  r.set_mesh(cactus);  // a new mesh drops the old list
  CHECK(r.num_simplified_faces() == 0);
}

TEST_CASE("a visible region: the same pixels inside it, nothing drawn outside it") {
  HeadlessRenderer headless(0);  // single-sampled: the cached-backdrop path the editor takes
  Renderer& r = headless.renderer();
  const Mesh cactus = make_cactus();
  r.set_mesh(cactus);
  const OrbitCamera camera = OrbitCamera::framing(r.rest_bounds(), 1.5);
  const int w = 120, h = 80;
  RenderStyle red;
  red.background_top = red.background_bottom = {1.0f, 0.0f, 0.0f};
  const Image before = headless.render(camera, w, h, red);
  const Image full = headless.render(camera, w, h, RenderStyle{});

  (void)headless.render(camera, w, h, red);
  RenderStyle limited;
  limited.visible_region = PixelRect{20, 10, 60, 50};
  const Image partial = headless.render(camera, w, h, limited);
  int inside_equal = 0, inside = 0, outside_kept = 0, outside = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Image rows run top to bottom; GL's y runs bottom to top.
      const int gl_y = h - 1 - y;
      const bool in = x >= 20 && x < 80 && gl_y >= 10 && gl_y < 60;
      const auto at = static_cast<std::size_t>(4 * (y * w + x));
      bool same_as_full = true, same_as_before = true;
      for (int c = 0; c < 4; ++c) {
        same_as_full = same_as_full && partial.rgba[at + c] == full.rgba[at + c];
        same_as_before = same_as_before && partial.rgba[at + c] == before.rgba[at + c];
      }
      (in ? inside : outside) += 1;
      if (in) inside_equal += same_as_full ? 1 : 0;
      if (!in) outside_kept += same_as_before ? 1 : 0;
    }
  CHECK(inside_equal == inside);
  CHECK(outside_kept == outside);
  CHECK(r.backdrop_redraws() >= 3);  // the cache is always drawn whole, whatever the region
}
