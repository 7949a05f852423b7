// HeadlessEgl: an OpenGL 4.5 core context on EGL's surfaceless platform (Mesa; llvmpipe where
// there is no GPU), drawing into an offscreen framebuffer of a given size.
#pragma once

#include "render/gl_context.h"

#include <memory>
#include <stdexcept>

namespace npr {

class GlError : public std::runtime_error {
    using std::runtime_error::runtime_error;
};

class HeadlessEgl final : public GlContext {
  public:
    /// Throws GlError saying what EGL refused (no surfaceless platform, no 4.5 core context).
    HeadlessEgl(int width, int height);
    ~HeadlessEgl() override;
    HeadlessEgl(const HeadlessEgl&) = delete;
    HeadlessEgl& operator=(const HeadlessEgl&) = delete;

    void makeCurrent() override;
    int width() const override { return width_; }
    int height() const override { return height_; }
    void present() override {}
    /// The offscreen framebuffer drawn into (bound as the draw target by makeCurrent).
    unsigned framebuffer() const { return framebuffer_; }

  private:
    int width_, height_;
    void* display_ = nullptr;
    void* context_ = nullptr;
    unsigned framebuffer_ = 0, colour_ = 0;
};

} // namespace npr
