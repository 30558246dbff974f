#include "render/backdrop_cache.h"

#include "render/gl_error.h"

namespace arapedit {

BackdropCache::~BackdropCache() { release(); }

void BackdropCache::release() {
  if (fbo_ != 0) gl_.DeleteFramebuffers(1, &fbo_);
  if (color_ != 0) gl_.DeleteTextures(1, &color_);
  fbo_ = color_ = 0;
  width_ = height_ = 0;
}

void BackdropCache::begin_redraw(const BackdropKey& key) {
  key_.reset();
  if (fbo_ == 0 || key.width != width_ || key.height != height_) {
    release();
    gl_.GenFramebuffers(1, &fbo_);
    gl_.GenTextures(1, &color_);
    gl_.BindTexture(GL_TEXTURE_2D, color_);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, key.width, key.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      release();
      throw GLError("BackdropCache: framebuffer of " + std::to_string(key.width) + "x" + std::to_string(key.height) +
                    " is incomplete");
    }
    width_ = key.width;
    height_ = key.height;
  }
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.Viewport(0, 0, width_, height_);
  key_ = key;
  ++redraws_;
  ARAPEDIT_GL_CHECK(gl_, "BackdropCache::begin_redraw");
}

}  // namespace arapedit
