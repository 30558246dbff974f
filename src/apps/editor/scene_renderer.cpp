#include "apps/editor/scene_renderer.h"

#include "render/gl_functions.h"
#include "render/offscreen_target.h"
#include "render/render_style.h"
#include "render/renderer.h"

namespace arapedit::editor {

struct SceneRenderer::Impl {
  explicit Impl(const GlFunctions& g) : gl(g), renderer(g) {}
  const GlFunctions& gl;
  Renderer renderer;
  std::vector<HandleMarker> markers;

  RenderStyle style_of(const SceneStyle& s) const {
    RenderStyle r;
    r.flat_shading = s.flat_shading;
    r.wireframe = s.wireframe;
    r.show_handles = s.show_handles;
    r.ground_grid = s.ground_grid;
    r.show_scalar_field = s.show_scalar_field;
    r.color_map = s.color_map;
    r.pixel_ratio = s.pixel_ratio;
    r.simplified_surface = s.simplified_surface;
    if (s.visible_region) {
      const auto& v = *s.visible_region;
      r.visible_region = PixelRect{v[0], v[1], v[2], v[3]};
    }
    return r;
  }
};

SceneRenderer::SceneRenderer(const GlFunctions& gl) : impl_(std::make_unique<Impl>(gl)) {}
SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::set_mesh(const Mesh& mesh) {
  impl_->renderer.set_mesh(mesh);
  has_mesh_ = mesh.num_vertices() > 0;
}

void SceneRenderer::update_positions(const Eigen::MatrixX3d& V) { impl_->renderer.update_positions(V); }

void SceneRenderer::update_packed(const std::vector<float>& positions, const std::vector<float>& normals) {
  impl_->renderer.update_packed(positions, normals);
}

void SceneRenderer::set_simplified_faces(const Eigen::MatrixX3i& F) { impl_->renderer.set_simplified_faces(F); }

int SceneRenderer::num_simplified_faces() const { return impl_->renderer.num_simplified_faces(); }

void SceneRenderer::set_markers(const std::vector<Marker>& markers) {
  auto& out = impl_->markers;
  out.clear();
  out.reserve(markers.size());
  for (const Marker& m : markers) {
    HandleMarker h;
    h.vertex = m.vertex;
    switch (m.kind) {
      case MarkerKind::anchor: h.role = MarkerRole::anchor; break;
      case MarkerKind::movable: h.role = MarkerRole::movable; break;
      case MarkerKind::selected: h.role = MarkerRole::selected; break;
      case MarkerKind::hovered: h.role = MarkerRole::hovered; break;
    }
    if (m.color) h.color = Rgb{(*m.color)[0], (*m.color)[1], (*m.color)[2]};
    out.push_back(h);
  }
  impl_->renderer.set_handles(out);
}

void SceneRenderer::set_scalar_field(const Eigen::VectorXd& values, double low, double high) {
  impl_->renderer.set_scalar_field(values, low, high);
}

void SceneRenderer::clear_scalar_field() { impl_->renderer.clear_scalar_field(); }

void SceneRenderer::draw(const OrbitCamera& camera, int width, int height, const SceneStyle& style) {
  impl_->renderer.draw(camera, width, height, impl_->style_of(style));
}

void SceneRenderer::clear(int width, int height) {
  const GlFunctions& gl = impl_->gl;
  gl.Viewport(0, 0, width, height);
  const RenderStyle defaults;
  gl.ClearColor(defaults.background_bottom[0], defaults.background_bottom[1],
                defaults.background_bottom[2], 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

Image SceneRenderer::render_image(const OrbitCamera& camera, int width, int height,
                                  const SceneStyle& style) {
  OffscreenTarget target(impl_->gl, width, height, 8);
  target.bind();
  impl_->renderer.draw(camera, width, height, impl_->style_of(style));
  Image image = target.read_pixels();  // leaves framebuffer 0 (the window) bound
  return image;
}

double SceneRenderer::last_update_seconds() const {
  return impl_->renderer.last_normals_seconds() + impl_->renderer.last_upload_seconds();
}

}  // namespace arapedit::editor
