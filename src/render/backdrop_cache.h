#pragma once
// BackdropCache: the frame's backdrop (background gradient + ground grid)
// kept in a colour texture, which the renderer copies into the frame with a one-texel-per-
// pixel draw while nothing the backdrop depends on changed. During a drag only the mesh
// moves, and on a software rasteriser the two full-screen shader passes cost about as much as
// the mesh itself. Used for single-sampled targets only (a per-pixel copy cannot fill the
// samples of a multisampled one); the owner keys it with every value the backdrop's passes read.
// \throw GLError when the framebuffer cannot be created.
// Thread-safety: GL thread only; `gl` must outlive it.
#include <array>
#include <optional>

#include "render/gl_functions.h"

namespace arapedit {

using Float3 = std::array<float, 3>;

/// The ground grid's uniforms (see shaders/grid.frag.glsl): camera and rest pose only, so a
/// drag never changes them.
struct GridUniforms {
  std::array<float, 16> inverse_view_projection{};  // column-major
  Float3 up{}, axis_u{}, axis_v{};
  float height = 0.0f, spacing = 1.0f;
  Float3 center{};
  float fade_radius = 1.0f;
  Float3 line_color{};
  bool operator==(const GridUniforms&) const = default;
};

/// The contact shadow's uniforms (shaders/shadow.*.glsl): it follows the posed mesh, so it is
/// drawn every frame over the cached backdrop instead of being part of it.
struct ShadowUniforms {
  std::array<float, 16> view_projection{};  // column-major
  Float3 center{}, axis_u{}, axis_v{};
  std::array<float, 2> radii{};
};

/// Every input of the backdrop passes; equal keys draw identical backdrops.
struct BackdropKey {
  int width = 0, height = 0;
  bool gradient = false;
  Float3 top{}, bottom{};  // sRGB; bottom is also the clear colour
  bool grid = false;
  GridUniforms grid_uniforms;
  bool operator==(const BackdropKey&) const = default;
};

class BackdropCache {
 public:
  explicit BackdropCache(const GlFunctions& gl) : gl_(gl) {}
  ~BackdropCache();
  BackdropCache(const BackdropCache&) = delete;
  BackdropCache& operator=(const BackdropCache&) = delete;

  /// True when the stored backdrop was drawn for `key`.
  [[nodiscard]] bool holds(const BackdropKey& key) const { return key_ && *key_ == key; }
  /// Binds the cache's framebuffer (resized to the key's size) for drawing the backdrop;
  /// the stored key becomes `key` (so a failed draw must call invalidate()).
  void begin_redraw(const BackdropKey& key);
  void invalidate() { key_.reset(); }
  /// The colour texture holding the backdrop (0 before the first redraw).
  [[nodiscard]] GLuint texture() const { return color_; }
  /// How many times the backdrop was redrawn (for tests: a static camera redraws once).
  [[nodiscard]] int redraws() const { return redraws_; }

 private:
  void release();

  const GlFunctions& gl_;
  GLuint fbo_ = 0, color_ = 0;
  int width_ = 0, height_ = 0;
  std::optional<BackdropKey> key_;
  int redraws_ = 0;
};

}  // namespace arapedit
