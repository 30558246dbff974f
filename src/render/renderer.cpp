#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "geometry/errors.h"
#include "geometry/mesh_topology.h"
#include "geometry/vertex_normals.h"
#include "render/gl_error.h"
#include "render/ground_grid.h"

namespace arapedit {

struct Renderer::Programs {
  ShaderProgram background, backdrop_copy, surface, surface_direct, grid, shadow, handles, regions;
  explicit Programs(const GlFunctions& gl)
      : background(gl, "fullscreen.vert.glsl", "", "background.frag.glsl"),
        backdrop_copy(gl, "fullscreen.vert.glsl", "", "backdrop_copy.frag.glsl"),
        surface(gl, "mesh.vert.glsl", "mesh.geom.glsl", "mesh.frag.glsl"),
        surface_direct(gl, "mesh.vert.glsl", "", "mesh.frag.glsl", {"DIRECT"}),
        grid(gl, "fullscreen.vert.glsl", "", "grid.frag.glsl"),
        shadow(gl, "shadow.vert.glsl", "", "shadow.frag.glsl"),
        handles(gl, "handles.vert.glsl", "", "handles.frag.glsl"),
        regions(gl, "region.vert.glsl", "", "region.frag.glsl") {}
};

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Eigen::Vector3f vec3(const Rgb& c) { return {c[0], c[1], c[2]}; }

const Rgb& role_color(const HandleStyle& style, MarkerRole role) {
  switch (role) {
    case MarkerRole::anchor: return style.anchor;
    case MarkerRole::movable: return style.movable;
    case MarkerRole::selected: return style.selected;
    case MarkerRole::hovered: return style.hovered;
  }
  return style.anchor;
}

float role_radius(const HandleStyle& style, MarkerRole role) {
  return role == MarkerRole::selected || role == MarkerRole::hovered ? style.emphasized_radius : style.radius;
}

std::uint8_t to_byte(float c) { return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

Renderer::Renderer(const GlFunctions& gl)
    : gl_(gl), programs_(std::make_unique<Programs>(gl)), buffers_(gl), backdrop_(gl) {
  gl_.GenVertexArrays(1, &empty_vao_);
  try {
    ARAPEDIT_GL_CHECK_ALWAYS(gl_, "Renderer: creating the empty vertex array");
  } catch (...) {
    gl_.DeleteVertexArrays(1, &empty_vao_);  // members are destroyed, but not by ~Renderer
    throw;
  }
}

Renderer::~Renderer() { gl_.DeleteVertexArrays(1, &empty_vao_); }

void Renderer::reload_shaders() {
  programs_ = std::make_unique<Programs>(gl_);
  ++shader_builds_;
}

void Renderer::set_mesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  if (V.size() > 0 && !V.allFinite()) throw InvalidInputError("Renderer::set_mesh: a vertex position is not finite");
  buffers_.set_topology(F, static_cast<int>(V.rows()));  // validates the indices
  faces_ = F;
  positions_.assign(static_cast<std::size_t>(V.rows()) * 3, 0.0f);
  normals_.assign(static_cast<std::size_t>(V.rows()) * 3, 0.0f);
  handle_colors_.assign(static_cast<std::size_t>(V.rows()) * 4, 0);
  handle_radii_.assign(static_cast<std::size_t>(V.rows()), 0.0f);
  handle_roles_.assign(static_cast<std::size_t>(V.rows()), -1);
  handles_.clear();
  handle_indices_.clear();
  marked_.clear();
  simplified_faces_.resize(0, 3);
  handle_style_applied_ = false;
  scalars_.clear();
  has_scalars_ = false;
  rest_bounds_ = bounding_box_of_faces(V, F);
  closed_outward_ = is_closed_outward(V, F);
  upload_positions(V);
}

void Renderer::set_simplified_faces(const Eigen::MatrixX3i& F) {
  buffers_.set_simplified_topology(F);  // validates the indices
  simplified_faces_ = F;
  handle_style_applied_ = false;  // the regions are listed over this topology too
}

void Renderer::update_positions(const Eigen::MatrixX3d& V) {
  if (V.rows() != buffers_.num_vertices())
    throw InvalidInputError("Renderer::update_positions: " + std::to_string(V.rows()) +
                            " positions for a mesh of " + std::to_string(buffers_.num_vertices()) +
                            " vertices (use set_mesh for a new mesh)");
  upload_positions(V);
}

void Renderer::update_packed(std::span<const float> positions, std::span<const float> normals) {
  const auto n = static_cast<std::size_t>(buffers_.num_vertices()) * 3;
  if (positions.size() != n || normals.size() != n)
    throw InvalidInputError("Renderer::update_packed: " + std::to_string(positions.size()) + " position and " +
                            std::to_string(normals.size()) + " normal floats for a mesh of " +
                            std::to_string(buffers_.num_vertices()) + " vertices (expected 3 per vertex)");
  const auto start = Clock::now();
  BoundingBox box;
  if (n > 0) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    bool finite = true;
    for (std::size_t i = 0; i < n; i += 3) {
      const Eigen::Vector3f p(positions[i], positions[i + 1], positions[i + 2]);
      finite = finite && p.allFinite();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (!finite) throw InvalidInputError("Renderer::update_packed: a vertex position is not finite");
    box.min = lo.cast<double>();
    box.max = hi.cast<double>();
  }
  bounds_ = box;
  last_normals_seconds_ = seconds_since(start);
  const auto upload_start = Clock::now();
  buffers_.upload_positions_and_normals(positions, normals);
  last_upload_seconds_ = seconds_since(upload_start);
}

void Renderer::upload_positions(const Eigen::MatrixX3d& V) {
  const auto start = Clock::now();
  pack_positions(V, positions_);
  // Scan the packed floats: it is cache-hot, and catches NaN before it reaches the screen.
  BoundingBox box;
  if (V.rows() > 0) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    bool finite = true;
    for (std::size_t i = 0; i < positions_.size(); i += 3) {
      const Eigen::Vector3f p(positions_[i], positions_[i + 1], positions_[i + 2]);
      finite = finite && p.allFinite();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (!finite) throw InvalidInputError("Renderer::update_positions: a vertex position is not finite");
    box.min = lo.cast<double>();
    box.max = hi.cast<double>();
  }
  bounds_ = box;
  compute_vertex_normals(std::span<const float>(positions_), faces_, normals_);
  last_normals_seconds_ = seconds_since(start);
  const auto upload_start = Clock::now();
  buffers_.upload_positions_and_normals(positions_, normals_);
  last_upload_seconds_ = seconds_since(upload_start);
}

void Renderer::set_handles(std::span<const HandleMarker> markers) {
  const int nv = buffers_.num_vertices();
  for (const auto& m : markers) {
    if (m.vertex < 0 || m.vertex >= nv)
      throw InvalidInputError("Renderer::set_handles: vertex " + std::to_string(m.vertex) + " is outside [0, " +
                              std::to_string(nv) + ")");
    if (static_cast<int>(m.role) < 0 || static_cast<int>(m.role) > static_cast<int>(MarkerRole::hovered))
      throw InvalidInputError("Renderer::set_handles: vertex " + std::to_string(m.vertex) + " has no marker role (" +
                              std::to_string(static_cast<int>(m.role)) + ")");
  }
  // The editor re-sets its markers on every frame of a drag: an unchanged list costs a compare.
  if (std::equal(markers.begin(), markers.end(), handles_.begin(), handles_.end())) return;
  handles_.assign(markers.begin(), markers.end());
  handle_style_applied_ = false;  // colours are (re)computed and uploaded at the next draw
}

void Renderer::apply_handle_style(const HandleStyle& style) {
  if (handle_style_applied_ && applied_handle_style_ == style) return;
  for (std::uint32_t v : marked_) handle_roles_[v] = -1;
  marked_.clear();
  for (const auto& m : handles_) {
    const bool highlight = m.role == MarkerRole::selected || m.role == MarkerRole::hovered;
    const Rgb& c = m.color && !highlight ? *m.color : role_color(style, m.role);
    std::uint8_t* rgba = handle_colors_.data() + 4 * static_cast<std::size_t>(m.vertex);
    rgba[0] = to_byte(c[0]);
    rgba[1] = to_byte(c[1]);
    rgba[2] = to_byte(c[2]);
    rgba[3] = 255;
    handle_radii_[static_cast<std::size_t>(m.vertex)] = role_radius(style, m.role);
    // A vertex listed twice is drawn once, with its last role (written last here).
    std::int8_t& role = handle_roles_[static_cast<std::size_t>(m.vertex)];
    if (role < 0) marked_.push_back(static_cast<std::uint32_t>(m.vertex));
    role = static_cast<std::int8_t>(m.role);
  }
  std::array<int, 4> per_role{};
  for (std::uint32_t v : marked_) ++per_role[static_cast<std::size_t>(handle_roles_[v])];
  std::array<bool, 4> dense{};
  for (std::size_t r = 0; r < dense.size(); ++r) dense[r] = per_role[r] > style.max_discs_per_role;

  // Every role tints the triangles all of whose corners have it (a pass over just those, see
  // draw_regions); a role of at most max_discs_per_role vertices also draws its vertices as discs,
  // a denser one only those on no such triangle (a lone pin, a one-vertex-wide line), which tint
  // nothing visible. Crossing the limit then takes the discs away from a region already tinted.
  std::vector<std::uint8_t> in_region(handle_roles_.size(), 0);
  std::vector<std::uint32_t> regions, simplified_regions;
  const auto list_regions = [&](const Eigen::MatrixX3i& faces, std::vector<std::uint32_t>& out, bool mark) {
    if (marked_.empty()) return;
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
      const int a = faces(f, 0), b = faces(f, 1), c = faces(f, 2);
      const std::int8_t r = handle_roles_[static_cast<std::size_t>(a)];
      if (r < 0 || handle_roles_[static_cast<std::size_t>(b)] != r || handle_roles_[static_cast<std::size_t>(c)] != r)
        continue;
      out.insert(out.end(), {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(c)});
      if (mark)
        in_region[static_cast<std::size_t>(a)] = in_region[static_cast<std::size_t>(b)] =
            in_region[static_cast<std::size_t>(c)] = 1;
    }
  };
  list_regions(faces_, regions, true);
  list_regions(simplified_faces_, simplified_regions, false);
  handle_indices_.clear();
  int first = buffers_.num_vertices(), last = -1;  // every marked vertex: discs and regions take its colour
  for (std::uint32_t v : marked_) {
    first = std::min(first, static_cast<int>(v));
    last = std::max(last, static_cast<int>(v));
    if (!in_region[v] || !dense[static_cast<std::size_t>(handle_roles_[v])]) handle_indices_.push_back(v);
  }
  const int count = last >= first ? last - first + 1 : 0;
  if (!marked_.empty() || buffers_.num_handles() > 0)  // no buffers for a mesh that never had handles
    buffers_.upload_handles(handle_colors_, handle_radii_, count > 0 ? first : 0, count, handle_indices_);
  if (!regions.empty() || buffers_.num_region_triangles() > 0 || buffers_.num_region_triangles(true) > 0)
    buffers_.upload_regions(regions, simplified_regions);
  applied_handle_style_ = style;
  handle_style_applied_ = true;
}

void Renderer::set_scalar_field(const Eigen::VectorXd& values, double low, double high) {
  if (values.size() != buffers_.num_vertices())
    throw InvalidInputError("Renderer::set_scalar_field: " + std::to_string(values.size()) + " values for " +
                            std::to_string(buffers_.num_vertices()) + " vertices");
  if (!std::isfinite(low) || !std::isfinite(high))
    throw InvalidInputError("Renderer::set_scalar_field: the range is not finite");
  const double span = high - low;
  scalars_.resize(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const double t = span != 0.0 ? (values[i] - low) / span : 0.5;
    scalars_[static_cast<std::size_t>(i)] = std::isnan(t) ? 0.0f : static_cast<float>(std::clamp(t, 0.0, 1.0));
  }
  buffers_.upload_scalars(scalars_);
  has_scalars_ = true;
}

void Renderer::clear_scalar_field() {
  has_scalars_ = false;
  buffers_.disable_scalars();
}

void Renderer::draw(const OrbitCamera& camera, int width, int height, const RenderStyle& style) {
  if (width <= 0 || height <= 0)
    throw InvalidInputError("Renderer::draw: viewport " + std::to_string(width) + "x" + std::to_string(height) +
                            " is empty");
  const double aspect = static_cast<double>(width) / height;
  const Eigen::Matrix4d view = camera.view_matrix();
  const Eigen::Matrix4d projection = camera.projection_matrix(aspect);
  const Eigen::Matrix4f view_f = view.cast<float>();
  const Eigen::Matrix4f projection_f = projection.cast<float>();

  GLint target = 0, samples = 0;
  gl_.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  gl_.GetIntegerv(GL_SAMPLES, &samples);
  ShadowUniforms shadow;
  const BackdropKey key = backdrop_key(camera, projection * view, width, height, style, &shadow);

  gl_.Viewport(0, 0, width, height);
  gl_.Disable(GL_SCISSOR_TEST);  // the backdrop cache is always drawn whole
  // What is drawn into the target is limited to the visible region; clears are not: llvmpipe
  // clears a whole surface per tile for free, a scissored clear pixel by pixel.
  auto limit_to_visible_region = [&] {
    if (!style.visible_region) return;
    const PixelRect& r = *style.visible_region;
    gl_.Enable(GL_SCISSOR_TEST);
    gl_.Scissor(r.x, r.y, std::max(r.width, 0), std::max(r.height, 0));
  };
  gl_.DepthMask(GL_TRUE);
  gl_.ClearColor(key.bottom[0], key.bottom[1], key.bottom[2], 1.0f);
  gl_.ClearDepth(1.0);
  gl_.Disable(GL_CULL_FACE);
  gl_.Disable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  // The backdrop goes first and writes no depth: the opaque surface then covers it, exactly
  // as if it were drawn over a cached copy.
  if ((key.gradient || key.grid) && samples == 0 && style.cache_backdrop) {
    if (!backdrop_.holds(key)) {
      backdrop_.begin_redraw(key);
      try {
        gl_.Clear(GL_COLOR_BUFFER_BIT);
        draw_backdrop(key);
      } catch (...) {
        backdrop_.invalidate();
        gl_.BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target));
        throw;
      }
      // Only after a redraw: re-binding a window's framebuffer makes Mesa re-validate the
      // drawable, a round trip to the X server that took ~12 ms a frame under Xvfb.
      gl_.BindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(target));
      gl_.Viewport(0, 0, width, height);
    }
    gl_.Clear(GL_DEPTH_BUFFER_BIT);
    limit_to_visible_region();
    draw_cached_backdrop();
  } else {
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    limit_to_visible_region();
    draw_backdrop(key);
  }
  if (key.grid) draw_shadow(shadow);  // with the grid: under the mesh, seen from above

  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  // Back faces are shaded (brick red), not culled, so open meshes stay readable; a closed,
  // outward-oriented mesh shows none from outside, and skipping them nearly halves llvmpipe's
  // surface cost.
  const bool cull = style.cull_hidden_back_faces && closed_outward_;
  if (style.show_handles) apply_handle_style(style.handles);
  if (cull) gl_.Enable(GL_CULL_FACE);
  draw_surface(view_f, projection_f, width, height, style);
  if (style.show_handles && buffers_.num_region_triangles(style.simplified_surface) > 0)
    draw_regions(view_f, projection_f, style);
  if (cull) gl_.Disable(GL_CULL_FACE);
  if (style.show_handles && buffers_.num_handles() > 0) draw_handles(camera, view_f, projection_f, height, style);

  gl_.DepthMask(GL_TRUE);
  gl_.DepthFunc(GL_LESS);
  gl_.Disable(GL_BLEND);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.UseProgram(0);
  gl_.BindVertexArray(0);
  ARAPEDIT_GL_CHECK(gl_, "Renderer::draw");
}

BackdropKey Renderer::backdrop_key(const OrbitCamera& camera, const Eigen::Matrix4d& view_projection, int width,
                                   int height, const RenderStyle& style, ShadowUniforms* shadow) const {
  BackdropKey key;
  key.width = width;
  key.height = height;
  key.gradient = style.background_gradient;
  key.top = style.background_top;
  key.bottom = style.background_bottom;
  // Seen from below, a floor would only veil the mesh: show it from above only.
  const Eigen::Vector3d up = camera.world_up();
  const double ground = rest_bounds_.min.dot(up);
  key.grid = style.ground_grid && buffers_.num_vertices() > 0 && camera.eye().dot(up) > ground;
  if (!key.grid) return key;

  auto to3 = [](const Eigen::Vector3d& v) { return Float3{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())}; };
  auto to16 = [](const Eigen::Matrix4d& m) {
    std::array<float, 16> a{};
    for (int i = 0; i < 16; ++i) a[static_cast<std::size_t>(i)] = static_cast<float>(m(i % 4, i / 4));
    return a;
  };
  Eigen::Vector3d axis_u, axis_v;
  ground_plane_axes(camera.up_axis, axis_u, axis_v);
  const double diagonal = std::max(rest_bounds_.diagonal(), 1e-9);
  // Slightly below the lowest rest vertex so a flat bottom does not z-fight with the grid.
  const double height_on_up = ground - 1e-3 * diagonal;
  auto on_plane = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return p - (p.dot(up) - height_on_up) * up; };
  const Eigen::Vector3d extent = bounds_.max - bounds_.min;
  if (shadow) {
    shadow->view_projection = to16(view_projection);
    shadow->center = to3(on_plane(bounds_.center()));
    shadow->axis_u = to3(axis_u);
    shadow->axis_v = to3(axis_v);
    shadow->radii = {static_cast<float>(0.6 * std::abs(extent.dot(axis_u)) + 0.05 * diagonal),
                     static_cast<float>(0.6 * std::abs(extent.dot(axis_v)) + 0.05 * diagonal)};
  }

  GridUniforms& g = key.grid_uniforms;
  g.inverse_view_projection = to16(view_projection.inverse());
  g.up = to3(up);
  g.axis_u = to3(axis_u);
  g.axis_v = to3(axis_v);
  g.height = static_cast<float>(height_on_up);
  g.spacing = static_cast<float>(ground_grid_spacing(rest_bounds_, camera.up_axis));
  g.center = to3(on_plane(rest_bounds_.center()));
  g.fade_radius = static_cast<float>(1.6 * diagonal);
  g.line_color = style.grid_color;
  return key;
}

void Renderer::draw_without_depth(GLsizei vertices, bool blend) {
  // The buffer-less passes (background, backdrop copy, grid, shadow): vertices come from
  // gl_VertexID; no depth test or write, blended when translucent.
  gl_.Disable(GL_DEPTH_TEST);
  gl_.DepthMask(GL_FALSE);
  if (blend) gl_.Enable(GL_BLEND);
  gl_.BindVertexArray(empty_vao_);
  gl_.DrawArrays(GL_TRIANGLES, 0, vertices);
  if (blend) gl_.Disable(GL_BLEND);
  gl_.DepthMask(GL_TRUE);
}

void Renderer::draw_cached_backdrop() {
  const auto& p = programs_->backdrop_copy;
  p.use();
  p.set("u_backdrop", 0);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, backdrop_.texture());
  draw_without_depth(3, false);
  gl_.BindTexture(GL_TEXTURE_2D, 0);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: cached backdrop");
}

void Renderer::draw_backdrop(const BackdropKey& key) {
  if (key.gradient) draw_background(key);
  if (key.grid) draw_grid(key.grid_uniforms);
}

void Renderer::draw_background(const BackdropKey& key) {
  const auto& p = programs_->background;
  p.use();
  p.set("u_top", vec3(key.top));
  p.set("u_bottom", vec3(key.bottom));
  draw_without_depth(3, false);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: background");
}

void Renderer::draw_surface(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width, int height,
                            const RenderStyle& style) {
  if (buffers_.num_triangles() == 0) return;
  // The geometry stage is only needed for flat shading (face normals) and the wireframe
  // (edge distances); skipping it otherwise roughly halves llvmpipe's surface cost.
  const bool direct = !style.flat_shading && !style.wireframe;
  const auto& p = direct ? programs_->surface_direct : programs_->surface;
  p.use();
  p.set("u_view", view);
  p.set("u_projection", projection);
  p.set("u_viewport_size", Eigen::Vector2f(static_cast<float>(width), static_cast<float>(height)));
  p.set("u_flat_shading", style.flat_shading ? 1 : 0);
  p.set("u_wireframe", style.wireframe ? 1 : 0);
  p.set("u_wire_width", style.wireframe_width * style.pixel_ratio);
  p.set("u_wire_color", Eigen::Vector4f(style.wireframe_color[0], style.wireframe_color[1],
                                        style.wireframe_color[2], style.wireframe_opacity));
  p.set("u_front_color", vec3(style.surface_color));
  p.set("u_back_color", vec3(style.back_color));
  const bool scalars = has_scalars_ && style.show_scalar_field;
  p.set("u_use_scalar", scalars ? 1 : 0);
  if (scalars) {
    const auto keys = color_map_keys(style.color_map);
    gl_.Uniform3fv(p.location("u_colormap"), static_cast<GLsizei>(keys.size()), keys.front().data());
    p.set("u_colormap_size", static_cast<int>(keys.size()));
  }
  buffers_.draw_triangles(style.simplified_surface);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: surface");
}

void Renderer::draw_grid(const GridUniforms& g) {
  const auto& p = programs_->grid;
  p.use();
  gl_.UniformMatrix4fv(p.location("u_inverse_view_projection"), 1, GL_FALSE, g.inverse_view_projection.data());
  p.set("u_up", vec3(g.up));
  p.set("u_axis_u", vec3(g.axis_u));
  p.set("u_axis_v", vec3(g.axis_v));
  p.set("u_height", g.height);
  p.set("u_spacing", g.spacing);
  p.set("u_center", vec3(g.center));
  p.set("u_fade_radius", g.fade_radius);
  p.set("u_line_color", vec3(g.line_color));
  // Translucent and depth-less: nothing is drawn yet when it runs, and the surface covers it.
  draw_without_depth(3, true);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: ground grid");
}

void Renderer::draw_shadow(const ShadowUniforms& u) {
  const auto& p = programs_->shadow;
  p.use();
  gl_.UniformMatrix4fv(p.location("u_view_projection"), 1, GL_FALSE, u.view_projection.data());
  p.set("u_shadow_center", vec3(u.center));
  p.set("u_axis_u", vec3(u.axis_u));
  p.set("u_axis_v", vec3(u.axis_v));
  p.set("u_shadow_radii", Eigen::Vector2f(u.radii[0], u.radii[1]));
  draw_without_depth(6, true);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: contact shadow");
}

void Renderer::draw_regions(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const RenderStyle& style) {
  const auto& p = programs_->regions;
  p.use();
  p.set("u_view", view);
  p.set("u_projection", projection);
  p.set("u_tint_strength", style.handles.tint_strength);
  // The region's triangles are the surface's own: drawn a hair nearer, they pass where it was
  // drawn, and the blend multiplies the shaded surface by the role's colour.
  gl_.Enable(GL_BLEND);
  gl_.BlendFuncSeparate(GL_DST_COLOR, GL_ZERO, GL_ZERO, GL_ONE);
  gl_.DepthMask(GL_FALSE);
  gl_.DepthFunc(GL_LEQUAL);
  gl_.Enable(GL_POLYGON_OFFSET_FILL);
  gl_.PolygonOffset(-1.0f, -1.0f);
  buffers_.draw_regions(style.simplified_surface);
  gl_.Disable(GL_POLYGON_OFFSET_FILL);
  gl_.DepthFunc(GL_LESS);
  gl_.DepthMask(GL_TRUE);
  gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl_.Disable(GL_BLEND);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: handle regions");
}

void Renderer::draw_handles(const OrbitCamera& camera, const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                            int height, const RenderStyle& style) {
  const auto& p = programs_->handles;
  p.use();
  p.set("u_view", view);
  p.set("u_projection", projection);
  const double half_fov = 0.5 * camera.fov_y_degrees * std::numbers::pi / 180.0;
  p.set("u_world_per_pixel", static_cast<float>(2.0 * std::tan(half_fov) / height));
  p.set("u_pixel_ratio", style.pixel_ratio);
  gl_.Enable(GL_PROGRAM_POINT_SIZE);
  gl_.Enable(GL_BLEND);
  gl_.DepthMask(GL_FALSE);
  if (style.handles.occluded_opacity > 0.0f) {  // faint pass for the handles behind the surface
    gl_.DepthFunc(GL_GREATER);
    p.set("u_opacity", style.handles.occluded_opacity);
    buffers_.draw_handles();
  }
  gl_.DepthFunc(GL_LEQUAL);
  p.set("u_opacity", 1.0f);
  buffers_.draw_handles();
  gl_.Disable(GL_PROGRAM_POINT_SIZE);
  ARAPEDIT_GL_CHECK(gl_, "Renderer: handles");
}

}  // namespace arapedit
