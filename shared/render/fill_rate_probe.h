// FillRateProbe: the least a GPU can do for the same quads (instanced, textured, blended),
// so benchmarks can report the renderer's frame time against this machine's limit.
#pragma once

#include "primitives/primitive.h"

#include <span>

namespace npr {

class FillRateProbe {
  public:
    /// Needs a current OpenGL 4.5 core context; a mipmapped 256x256 R8 texture array of `layers`.
    explicit FillRateProbe(int layers = 4);
    ~FillRateProbe();
    FillRateProbe(const FillRateProbe&) = delete;
    FillRateProbe& operator=(const FillRateProbe&) = delete;

    /// Uploads the quads once (position, size and texture of each record; no rotation).
    void setQuads(std::span<const Primitive> quads);
    /// Clears and draws every quad, axis-aligned, sampling the texture and blending.
    void draw(float canvasWidth, float canvasHeight, int targetWidth, int targetHeight);
    /// Waits for the GPU to finish (for timing).
    static void finish();

  private:
    unsigned program_ = 0, vao_ = 0, buffer_ = 0, texture_ = 0;
    int count_ = 0, uView_ = -1;
};

} // namespace npr
