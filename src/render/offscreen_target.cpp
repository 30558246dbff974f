#include "render/offscreen_target.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "geometry/errors.h"
#include "render/gl_error.h"

namespace arapedit {
namespace {
constexpr int kMaxSide = 16384;

// An incomplete framebuffer here is the driver refusing the size: llvmpipe, for one, takes at
// most ~2^29 samples in all (16384 x 8192 with one, 16384 x 16384 without multisampling).
void require_complete(const GlFunctions& gl, const char* which, int width, int height, int samples) {
  const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status == GL_FRAMEBUFFER_COMPLETE) return;
  char text[200];
  std::snprintf(text, sizeof text,
                "cannot make a %dx%d image%s: the OpenGL driver refused the %s framebuffer (status 0x%x); "
                "try fewer samples or a smaller size",
                width, height,
                samples > 0 ? (" with " + std::to_string(samples) + " samples per pixel").c_str() : "", which,
                static_cast<unsigned>(status));
  throw GLError(text);
}
}  // namespace

OffscreenTarget::OffscreenTarget(const GlFunctions& gl, int width, int height, int samples)
    : gl_(gl), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
    throw InvalidInputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                            " is outside 1..16384 per side");
  GLint max_samples = 0;
  gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(samples, 0, static_cast<int>(max_samples));
  if (samples_ <= 1) samples_ = 0;

  GLuint fbos[2];
  gl_.GenFramebuffers(2, fbos);
  draw_fbo_ = fbos[0];
  resolve_fbo_ = fbos[1];
  GLuint rbs[3];
  gl_.GenRenderbuffers(3, rbs);
  color_rb_ = rbs[0];
  depth_rb_ = rbs[1];
  resolve_rb_ = rbs[2];

  auto storage = [&](GLuint rb, GLenum format, int sample_count) {
    gl_.BindRenderbuffer(GL_RENDERBUFFER, rb);
    if (sample_count > 0)
      gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, sample_count, format, width, height);
    else
      gl_.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  };
  storage(color_rb_, GL_RGBA8, samples_);
  storage(depth_rb_, GL_DEPTH_COMPONENT24, samples_);
  storage(resolve_rb_, GL_RGBA8, 0);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, 0);

  try {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
    require_complete(gl_, "draw", width, height, samples_);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb_);
    require_complete(gl_, "resolve", width, height, 0);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    ARAPEDIT_GL_CHECK_ALWAYS(gl_, "OffscreenTarget: creating framebuffers");
  } catch (...) {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl_.DeleteFramebuffers(2, fbos);
    gl_.DeleteRenderbuffers(3, rbs);
    throw;
  }
}

OffscreenTarget::~OffscreenTarget() {
  const GLuint fbos[2] = {draw_fbo_, resolve_fbo_};
  gl_.DeleteFramebuffers(2, fbos);
  const GLuint rbs[3] = {color_rb_, depth_rb_, resolve_rb_};
  gl_.DeleteRenderbuffers(3, rbs);
}

void OffscreenTarget::bind() const {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  gl_.Viewport(0, 0, width_, height_);
}

Image OffscreenTarget::read_pixels() const {
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
  Image image(width_, height_);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
  ARAPEDIT_GL_CHECK_ALWAYS(gl_, "OffscreenTarget::read_pixels");
  // GL rows start at the bottom; images start at the top.
  const auto row = static_cast<std::size_t>(width_) * 4;
  std::vector<std::uint8_t> swap(row);
  for (int y = 0; y < height_ / 2; ++y) {
    std::uint8_t* a = image.rgba.data() + static_cast<std::size_t>(y) * row;
    std::uint8_t* b = image.rgba.data() + static_cast<std::size_t>(height_ - 1 - y) * row;
    std::memcpy(swap.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, swap.data(), row);
  }
  return image;
}

}  // namespace arapedit
