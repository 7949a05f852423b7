// OverlayRenderer: draws the overlay (shared/protocol/overlay.h) over the layers, through
// the same view as the primitives. Shapes go up whole when the overlay changes (a few
// hundred of them); the label atlas only when the labels do.
#pragma once

#include "protocol/overlay.h"

#include <string>
#include <vector>

namespace npr {

class OverlayRenderer {
  public:
    OverlayRenderer();
    ~OverlayRenderer();
    OverlayRenderer(const OverlayRenderer&) = delete;
    OverlayRenderer& operator=(const OverlayRenderer&) = delete;

    void set(const Overlay& overlay);
    bool empty() const { return count_ == 0; }
    /// Draws with the viewport the renderer set up (its span and margin), blending as it does.
    void draw(float viewX, float viewY, float viewW, float viewH, int targetW, int targetH,
              int span, int margin);

  private:
    unsigned program_ = 0, buffer_ = 0, atlas_ = 0, vao_ = 0;
    int uView_ = -1, uTarget_ = -1, uInvHalfSpan_ = -1, uMargin_ = -1, uAtlasSize_ = -1;
    size_t count_ = 0, capacity_ = 0;
    std::vector<std::string> labels_;
    std::vector<float> atlasUv_; ///< per label: u0 v0 u1 v1
    std::vector<float> aspect_;  ///< per label: cell width / cell height
    int atlasWidth_ = 1, atlasHeight_ = 1;
    std::vector<float> staging_;
};

} // namespace npr
