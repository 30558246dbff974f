#include "render/backdrop_cache.h"

#include "render/gl_error.h"

namespace arapedit {

BackdropCache::~BackdropCache() { release(); }

void BackdropCache::release() {
  if (fbo_ != 0) gl_.DeleteFramebuffers(1, &fbo_);
  if (color_ != 0) gl_.DeleteRenderbuffers(1, &color_);
  fbo_ = color_ = 0;
  width_ = height_ = 0;
}

void BackdropCache::begin_redraw(const BackdropKey& key) {
  key_.reset();
  if (fbo_ == 0 || key.width != width_ || key.height != height_) {
    release();
    gl_.GenFramebuffers(1, &fbo_);
    gl_.GenRenderbuffers(1, &color_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, color_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, key.width, key.height);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, 0);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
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

void BackdropCache::copy_into(GLuint target) const {
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
  gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, target);
  ARAPEDIT_GL_CHECK(gl_, "BackdropCache::copy_into");
}

}  // namespace arapedit
