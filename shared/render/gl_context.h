// GlContext: what the renderer needs from a display backend — a current OpenGL 4.5 core
// context and the size of the default target.
#pragma once

namespace npr {

class GlContext {
  public:
    virtual ~GlContext() = default;
    virtual void makeCurrent() = 0;
    virtual int width() const = 0;
    virtual int height() const = 0;
    /// Shows what was drawn (a window swaps buffers; headless does nothing).
    virtual void present() = 0;
};

} // namespace npr
