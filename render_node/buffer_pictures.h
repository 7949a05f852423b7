// The buffer made visible on a render node, which holds no buffers: the master sends a
// buffer of the active layer as a picture (protocol/buffer_image.h) only when it changes. A
// tile given over to a buffer ("show": "buffer:orientation") shows its rectangle of that
// picture in place of the canvas; while the palette's view is on, a canvas tile shows its
// rectangle of the view's picture in place of the primitives (the palettes stay on top).
#pragma once

#include "image/image_io.h"
#include "protocol/buffer_image.h"
#include "render/renderer.h"
#include "replica.h"
#include "wall/wall_config.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>

namespace npr {

class BufferPictures {
  public:
    explicit BufferPictures(const TileConfig& tile) : tile_(tile) {}

    /// A picture arrived: the renderer's background is it when this tile shows it. True when
    /// what the tile shows changed (it draws again).
    bool arrived(BufferImageMessage&& m, Renderer& renderer, const Replica& replica);
    /// The scene's background picture (by path) into the renderer, or the buffer picture
    /// shown in its place.
    void loadBackground(Renderer& renderer, const Replica& replica);
    /// The tile shows a picture instead of the primitives.
    bool showing() const { return shown_; }
    /// "show" and "bufferImages" for the node's stats.
    void stats(nlohmann::json& out) const;

  private:
    const TileConfig& tile_;
    bool shown_ = false;
    Image picture_; ///< the one shown
    uint64_t received_ = 0, used_ = 0;
    int overlayView_ = -1; ///< the palette's view (-1: off)
};

/// The regions a tile holds: none for a tile given over to a buffer.
std::vector<uint32_t> heldRegions(const WallConfig& wall, const TileConfig& tile);

} // namespace npr
