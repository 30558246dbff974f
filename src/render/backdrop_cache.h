#pragma once
// BackdropCache: the frame's backdrop (background gradient + ground grid and contact shadow)
// kept in a colour renderbuffer and copied into the frame with one blit while nothing it
// depends on changed. During a drag only the mesh moves, and on a software rasteriser two
// full-screen shader passes cost about as much as the mesh itself; a same-size blit is a copy.
// Used for single-sampled targets only (GL cannot blit into a multisampled one); the owner
// keys it with every value the backdrop's passes read.
// \throw GLError when the framebuffer cannot be created.
// Thread-safety: GL thread only; `gl` must outlive it.
#include <array>
#include <optional>

#include "render/gl_functions.h"

namespace arapedit {

using Float3 = std::array<float, 3>;

/// The ground grid's uniforms (see shaders/grid.frag.glsl).
struct GridUniforms {
  std::array<float, 16> view_projection{}, inverse_view_projection{};  // column-major
  Float3 up{}, axis_u{}, axis_v{};
  float height = 0.0f, spacing = 1.0f;
  Float3 center{};
  float fade_radius = 1.0f;
  Float3 shadow_center{};
  std::array<float, 2> shadow_radii{};
  Float3 line_color{};
  bool operator==(const GridUniforms&) const = default;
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
  /// Copies the stored backdrop into framebuffer `target` (same size) and binds `target`.
  void copy_into(GLuint target) const;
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
