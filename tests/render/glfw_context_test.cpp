// The window path: a GLFW context drives the very same Renderer, and its offscreen render
// matches OSMesa's. Needs a display (CTest runs it in a private Xvfb too); skips without one.
#include <doctest/doctest.h>

#include <cstdlib>

#include "geometry/procedural_shapes.h"
#include "golden_image.h"
#include "render/context/glfw_context.h"
#include "render/gl_error.h"
#include "render/headless_renderer.h"
#include "render/offscreen_target.h"
#include "render/renderer.h"
#include "render_scenes.h"

using namespace arapedit;

TEST_CASE("a GLFW window context renders the same image as OSMesa") {
  if (std::getenv("DISPLAY") == nullptr && std::getenv("WAYLAND_DISPLAY") == nullptr) {
    MESSAGE("skipped: no display (run it under tests/e2e/with_xvfb.py to test the window path)");
    return;
  }
  const Mesh cactus = make_cactus();
  const int w = test::kShotWidth, h = test::kShotHeight;
  const OrbitCamera camera = OrbitCamera::framing(bounding_box(cactus.V), test::kShotAspect);
  RenderStyle style;
  style.wireframe = true;

  Image window_image;
  {
    GlfwContext::Options options;
    options.visible = false;
    options.width = w;
    options.height = h;
    GlfwContext window(options);
    GlFunctions gl(GlfwContext::proc_loader());
    MESSAGE("window context: GL " << gl.version() << " on " << gl.renderer());
    Renderer renderer(gl);
    renderer.set_mesh(cactus);
    OffscreenTarget target(gl, w, h, 8);
    target.bind();
    renderer.draw(camera, w, h, style);
    window_image = target.read_pixels();
    // The default framebuffer takes the same draw (what the editor does every frame).
    int fw = 0, fh = 0;
    window.framebuffer_size(fw, fh);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    CHECK_NOTHROW(renderer.draw(camera, fw, fh, style));
    CHECK_NOTHROW(gl.check("drawing into the window", __FILE__, __LINE__));
  }
  HeadlessRenderer headless;
  headless.renderer().set_mesh(cactus);
  const Image osmesa_image = headless.render(camera, w, h, style);
  const auto diff = test::compare_images(window_image, osmesa_image, 40);
  MESSAGE("window vs OSMesa: " << 100.0 * diff.differing_fraction << "% of pixels differ");
  CHECK(diff.differing_fraction < 0.01);
}

TEST_CASE("without a display, GlfwContext throws GLError instead of crashing") {
  if (std::getenv("DISPLAY") != nullptr || std::getenv("WAYLAND_DISPLAY") != nullptr) return;
  GlfwContext::Options options;
  options.visible = false;
  CHECK_THROWS_AS(GlfwContext{options}, GLError);
}
